// The contact laws of the reference paper (Table 3, Fig. 5) and the plain benchmark law.
//
// Which law serves which pair (Table 3 of the paper); the pair-law table that applies them, with
// each class's reach and stiffness, is core/pair_laws.h:
//
//   pair          normal                                   tangential
//   ball–ball     Kelvin (k_n, C_n) + six-zone Fig. 5 law   Bingham-Hooke (k_s, C_s, bond_s)
//   ball–clump    Bingham (C_n, bond_n)                     Bingham-Hooke
//   clump–clump   Bingham (C_n, bond_n)                     Bingham-Hooke
//   ball–wall     Kelvin (k_n, C_n)                         Bingham-Hooke
//   clump–wall    Bingham (C_n, bond_n)                     Bingham-Hooke
//
// "ball" = two-phase concrete element, "clump" = a steel fibre member sphere.
// Sign convention: a positive normal force is repulsive; S is the gap of the law's surfaces
// and dS/dt its rate (positive when the pair separates).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/params.h"
#include "core/types.h"

namespace sfrscc::core {

enum class PairClass : uint8_t { kBallBall = 0, kBallClump = 1, kClumpClump = 2, kBallWall = 3, kClumpWall = 4 };
constexpr int kPairClassCount = 5;
const char* pair_class_name(PairClass c);

// State a contact carries from step to step (per-pair memory).
struct ContactHistory {
  Vec3 shear_force_N = Vec3::Zero();  // elastic tangential spring force, kept in the contact plane
  double normal_plastic_m = 0.0;      // Bingham slider displacement u_p (fibre contacts)
  uint8_t bridge = 0;                 // six-zone law: 1 while a paste bridge holds the pair
  uint8_t touching = 0;               // 1 after the first step in contact
  uint8_t near_hard = 0;              // fibre contacts: 1 while the member is near its hard limit
};

// A Bingham contact starts stress-free: on first touch the slider takes up the overlap except
// for this step's approach, u_p = max(0, overlap + (dS/dt) dt). Bodies created inside each
// other's paste (spawned fresh concrete) are then not shot apart by a stored spring force.
inline void start_bingham_contact(ContactHistory& h, double overlap_m, double gap_rate_m_per_s, double dt_s) {
  if (h.touching) return;
  const double approach_m = -gap_rate_m_per_s * dt_s;
  h.normal_plastic_m = overlap_m - approach_m > 0 ? overlap_m - approach_m : 0.0;
}

// ---------------------------------------------------------------------------------------------
// Fig. 5: element–element normal law, resolved for one pair (radii enter through the bridge).
struct SixZoneLaw {
  double paste_sum_m = 0;    // delta_p,i + delta_p,j: zone B is 0 <= S < paste_sum
  double k_n_N_per_m = 0;    // Kelvin spring of the paste layers
  double c_n_N_s_per_m = 0;  // Kelvin dashpot, acts in A–E
  double k_a_N_per_m = 0;    // aggregate stiffness added in A
  double rest_gap_m = 0;     // S_0 = paste_sum - F_B1/k_n: equilibrium gap, inside B
  double f_b1_N = 0;         // bridge peak (at S = paste_sum) and plateau level (zone C)
  double f_b2_N = 0;         // level where the decay (zone D) turns into the tail (zone E)
  double s_c_m = 0;          // end of the plateau C
  double s_d_m = 0;          // end of the decay D
  double s_rup_m = 0;        // rupture distance: zone F beyond it

  // Levels from the yield-stress neck: V_b = f_V (V_shell,i + V_shell,j),
  // F_B1 = sqrt(3) tau0 V_b / l0 with neck length l0 = paste_sum at formation (docs/model.md §2),
  // S_rup = paste_sum + V_b^(1/3); zone C is a plateau at F_B1 (a yield-stress neck of constant
  // section carries its yield force), D falls linearly to F_B2 = ratio*F_B1, E to zero at S_rup.
  static SixZoneLaw resolve(const SixZoneParams& p, double core_radius_i_m, double outer_radius_i_m,
                            double core_radius_j_m, double outer_radius_j_m);

  // Elastic (rate-independent) part of the curve F(S), with the bridge memory given.
  double elastic_force_N(double gap_m, bool bridged) const;
  // Full law: updates the bridge memory (forms when S <= paste_sum, breaks at S >= S_rup),
  // adds the dashpot where it acts (A, B, and C–E while bridged).
  double force_N(double gap_m, double gap_rate_m_per_s, uint8_t& bridge) const;
};

// Kelvin normal element against a wall; overlap = -gap of the outer (paste) surface.
// Adds the aggregate stiffness once the core reaches the wall (the core is rigid stone).
double kelvin_wall_force_N(const KelvinParams& p, double k_aggregate_N_per_m, double paste_gap_m,
                           double core_gap_m, double gap_rate_m_per_s);

// Bingham normal element: slider bond_n || dashpot C_n, in series with a stiff numerical spring
// k_num (a rigid slider cannot be stepped explicitly). Return mapping, unconditionally stable:
//   trial F* = k (delta - u_p);  |F*| <= bond: elastic, u_p unchanged;
//   else du_p = (F* - sign(F*) bond) / (k + C/dt),  F = F* - k du_p,
// i.e. F = bond + C du_p/dt on the yield surface (Bingham body). Tension is limited to
// tension_fraction*bond_n; with 0 the paste lets go freely (no suction).
// `overlap_m` is the penetration into the law's surface; `plastic_m` is the slider state.
double bingham_normal_force_N(const BinghamParams& p, double overlap_m, double dt_s, double& plastic_m);

// Bingham-Hooke tangential element: spring k_s in series with (slider bond_s || dashpot C_s),
// incremental history rotated with the contact plane, then the Coulomb criterion of the
// paper, read literally: |F_t| <= mu |F_n| (paper §4.3, |F^t_max| = mu |F^n|), applied after
// the Bingham-Hooke update. bond_s therefore limits the tangential force from above too:
// the slider yields at bond_s and the element flows at (|F| - bond_s)/C_s.
// Returns the tangential force on body a; v_t is a's tangential velocity relative to b.
// With cohesive_cap the bound is bond_s + mu max(F_n, 0) instead (SfrsccContactParams::
// cohesive_shear_cap): the paste's cohesion carries shear at zero normal force.
Vec3 bingham_hooke_force_N(const BinghamHookeParams& p, const Vec3& normal, const Vec3& v_t_m_per_s,
                           double dt_s, double normal_force_N, double mu, Vec3& shear_force_N,
                           bool cohesive_cap = false);

// Rotate a stored tangential force into the plane normal to `normal`, keeping its magnitude.
Vec3 rotate_into_plane(const Vec3& f, const Vec3& normal);

// Benchmark law (B1/B2): F_n = max(k_n delta - c_n dS/dt, 0); tangential spring k_t with
// history (projected onto the contact plane each step, as LIGGGHTS does), no tangential
// dashpot, |F_t| <= mu F_n.
double linear_hooke_normal_N(double k_n, double c_n, double overlap_m, double gap_rate_m_per_s);
Vec3 linear_hooke_tangential_N(double k_t, double mu, const Vec3& normal, const Vec3& v_t_m_per_s,
                               double dt_s, double normal_force_N, Vec3& shear_force_N);

// Kelvin constants from a contact time t_c and restitution e for the effective mass m*
// (docs/model.md §2): k = m*(pi^2 + ln^2 e)/t_c^2, C = -2 m* ln e / t_c.
KelvinParams kelvin_from_restitution(double effective_mass_kg, double contact_time_s, double restitution);
// Restitution of a linear Kelvin contact that ends at zero overlap: e = exp(-pi z/sqrt(1-z^2)).
double kelvin_restitution(double effective_mass_kg, const KelvinParams& p);

// ---------------------------------------------------------------------------------------------
// Inline definitions: these run once per contact and step (the pair loop); out of line
// they cost a call, and the rotation of the history could not be fused with the update (profile
// in tests/bench/README.md).

inline double SixZoneLaw::elastic_force_N(double s, bool bridged) const {
  if (s < 0.0) return k_n_N_per_m * (rest_gap_m - s) - k_a_N_per_m * s;        // A
  if (s < paste_sum_m) return k_n_N_per_m * (rest_gap_m - s);                  // B
  if (!bridged || s >= s_rup_m) return 0.0;                                     // F (or no bridge)
  if (s < s_c_m) return -f_b1_N;                                                // C: plateau
  if (s < s_d_m) return -(f_b1_N + (f_b2_N - f_b1_N) * (s - s_c_m) / (s_d_m - s_c_m));  // D: decay
  return -f_b2_N * (s_rup_m - s) / (s_rup_m - s_d_m);                           // E: tail
}

inline double SixZoneLaw::force_N(double s, double rate, uint8_t& bridge) const {
  // Bridge memory: a broken bridge forms again only after paste contact (S <= paste_sum).
  if (s <= paste_sum_m && f_b1_N > 0.0) bridge = 1;
  if (s >= s_rup_m) bridge = 0;
  const bool bridged = bridge != 0;
  const bool dashpot_acts = s < paste_sum_m || (bridged && s < s_rup_m);
  return elastic_force_N(s, bridged) - (dashpot_acts ? c_n_N_s_per_m * rate : 0.0);
}

inline double kelvin_wall_force_N(const KelvinParams& p, double k_a, double paste_gap_m, double core_gap_m, double rate) {
  if (paste_gap_m >= 0.0) return 0.0;
  double f = -p.k_n_N_per_m * paste_gap_m - p.c_n_N_s_per_m * rate;
  if (core_gap_m < 0.0) f -= k_a * core_gap_m;
  return f;
}

// The constants of the Bingham normal element for one time step: the divisions of the return
// mapping done once per step and class instead of once per contact.
struct BinghamStep {
  double k_N_per_m = 0, bond_N = 0, tension_limit_N = 0;
  double flexibility_m_per_N = 0;  // 1/(k + C/dt): backward-Euler flow of slider || dashpot
  double c_over_dt_N_per_m = 0;    // C/dt, for a contact whose spring is a share of k
  bool adhesive = false;           // tension_fraction > 0
  BinghamStep(const BinghamParams& p, double dt_s)
      : k_N_per_m(p.k_num_N_per_m),
        bond_N(p.bond_n_N),
        tension_limit_N(p.tension_fraction * p.bond_n_N),
        flexibility_m_per_N(1.0 / (p.k_num_N_per_m + p.c_n_N_s_per_m / dt_s)),
        c_over_dt_N_per_m(p.c_n_N_s_per_m / dt_s),
        adhesive(p.tension_fraction > 0.0) {}
};

// spring_share in (0, 1]: the contact's spring is spring_share k (the fibre's film spring shared
// by its members in the film, core/pair_laws.h), its flow 1/(spring_share k + C/dt); 1 gives the
// bits of the unshared element.
inline double bingham_normal_force_N(const BinghamStep& s, double overlap_m, double& plastic_m,
                                     double spring_share = 1.0) {
  const bool shared = spring_share != 1.0;
  const double k = shared ? spring_share * s.k_N_per_m : s.k_N_per_m;
  const double trial = k * (overlap_m - plastic_m);
  double f = trial;
  // Implicit (backward Euler) flow of the slider || dashpot unit: unconditionally stable.
  if (trial > s.bond_N) {
    const double flex = shared ? 1.0 / (k + s.c_over_dt_N_per_m) : s.flexibility_m_per_N;
    const double du = (trial - s.bond_N) * flex;
    plastic_m += du;
    f = trial - k * du;
  } else if (trial < -s.tension_limit_N) {
    if (!s.adhesive) {
      // No adhesion: the paste lets go, the slider follows the surface.
      plastic_m = overlap_m;
      f = 0.0;
    } else {
      const double flex = shared ? 1.0 / (k + s.c_over_dt_N_per_m) : s.flexibility_m_per_N;
      const double du = (trial + s.tension_limit_N) * flex;
      plastic_m += du;
      f = trial - k * du;
    }
  }
  return f;
}

inline double bingham_normal_force_N(const BinghamParams& p, double overlap_m, double dt_s, double& plastic_m) {
  return bingham_normal_force_N(BinghamStep(p, dt_s), overlap_m, plastic_m);
}

// Clump–clump and clump–wall (Table 3): the paste film of thickness p.paste_film_m, a Bingham
// element (slider in h) while it is squeezed (steel overlap + film > 0), then the steel's hard
// limit (k_hard, c_hard) once the steel itself overlaps. The film's spring k_num and the hard
// limit are both taken times `share`, the member's share of its fibre's film spring and hard
// limit (core/pair_laws.h, the shared stiff springs). touching: the film is squeezed, which is
// also where the member counts towards that share (h.near_hard).
inline double film_then_steel_force_N(const BinghamParams& p, const BinghamStep& step, double steel_overlap_m,
                                      double gap_rate_m_per_s, double dt_s, double share, ContactHistory& h,
                                      bool& touching) {
  const double overlap_m = steel_overlap_m + p.paste_film_m;
  touching = overlap_m > 0;
  double f_n = 0;
  if (touching) {
    start_bingham_contact(h, overlap_m, gap_rate_m_per_s, dt_s);
    f_n = bingham_normal_force_N(step, overlap_m, h.normal_plastic_m, share);
  }
  h.near_hard = touching;
  if (steel_overlap_m > 0)
    f_n += share * (p.k_hard_N_per_m * steel_overlap_m - p.c_hard_N_s_per_m * gap_rate_m_per_s);
  return f_n;
}

inline Vec3 rotate_into_plane(const Vec3& f, const Vec3& n) {
  const double mag2 = f.squaredNorm();
  if (mag2 == 0.0) return f;
  Vec3 t = f - n * n.dot(f);
  const double t2 = t.squaredNorm();
  if (t2 == 0.0) return Vec3::Zero();
  return t * std::sqrt(mag2 / t2);
}

// The constants of the Bingham-Hooke element for one time step. On yield the return mapping of
// (slider || dashpot) in series with the spring gives |F| = (|F*| + lambda bond_s)/(1 + lambda),
// lambda = k_s dt / C_s, i.e. |F| = keep |F*| + add with keep = 1/(1 + lambda),
// add = lambda bond_s/(1 + lambda); C_s = 0 (pure slider): keep = 0, add = bond_s.
struct BinghamHookeStep {
  double k_dt_N_s_per_m = 0;  // k_s dt: spring increment per unit tangential velocity
  double bond_N = 0, keep = 0, add_N = 0;
  bool cohesive_cap = false;  // cap bond_s + mu max(F_n, 0) instead of mu |F_n|
  BinghamHookeStep(const BinghamHookeParams& p, double dt_s, bool cohesive = false)
      : k_dt_N_s_per_m(p.k_s_N_per_m * dt_s), bond_N(p.bond_s_N), cohesive_cap(cohesive) {
    const double lambda = p.c_s_N_s_per_m > 0.0 ? p.k_s_N_per_m * dt_s / p.c_s_N_s_per_m : -1.0;
    keep = lambda >= 0.0 ? 1.0 / (1.0 + lambda) : 0.0;
    add_N = lambda >= 0.0 ? lambda * p.bond_s_N / (1.0 + lambda) : p.bond_s_N;
  }
};

// One square root on the common path: the yield and the Coulomb tests compare squares, and the
// two limits are applied as one rescaling, |F| = min(yielded |F*|, mu |F_n|).
inline Vec3 bingham_hooke_force_N(const BinghamHookeStep& s, const Vec3& n, const Vec3& v_t, double f_n, double mu,
                                  Vec3& shear) {
  Vec3 f = rotate_into_plane(shear, n) - s.k_dt_N_s_per_m * v_t;
  const double mag2 = f.squaredNorm();
  const double cap = s.cohesive_cap ? s.bond_N + mu * std::max(f_n, 0.0) : mu * std::abs(f_n);
  if (mag2 > s.bond_N * s.bond_N || mag2 > cap * cap) {
    const double mag = std::sqrt(mag2);
    const double yielded = mag > s.bond_N ? s.keep * mag + s.add_N : mag;
    f *= std::min(yielded, cap) / mag;
  }
  shear = f;
  return f;
}

inline Vec3 bingham_hooke_force_N(const BinghamHookeParams& p, const Vec3& n, const Vec3& v_t, double dt_s, double f_n,
                                  double mu, Vec3& shear, bool cohesive_cap) {
  return bingham_hooke_force_N(BinghamHookeStep(p, dt_s, cohesive_cap), n, v_t, f_n, mu, shear);
}

inline double linear_hooke_normal_N(double k_n, double c_n, double overlap_m, double rate) {
  if (overlap_m <= 0.0) return 0.0;
  return std::max(k_n * overlap_m - c_n * rate, 0.0);
}

inline Vec3 linear_hooke_tangential_N(double k_t, double mu, const Vec3& n, const Vec3& v_t, double dt_s, double f_n,
                                      Vec3& shear) {
  // The stored spring is projected onto the new contact plane without restoring its length, the
  // convention of LAMMPS/LIGGGHTS' history models (benchmark comparisons compare like with like:
  // keeping the length moved B1a's final packing height by 0.8 % from LIGGGHTS', projecting by
  // 0.18 %, tests/bench/README.md).
  Vec3 f = (shear - n * n.dot(shear)) - k_t * dt_s * v_t;
  const double cap = mu * f_n;
  const double mag2 = f.squaredNorm();
  if (mag2 > cap * cap) f *= cap / std::sqrt(mag2);  // mag2 > cap^2 >= 0: no division by zero
  shear = f;
  return f;
}

}  // namespace sfrscc::core
