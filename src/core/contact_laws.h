// The contact laws of the reference paper (Table 3, Fig. 5) and the plain benchmark law.
//
// Which law serves which pair (Table 3 of the paper); the single dispatch point that applies
// this table is ContactSolver::evaluate (core/contact_solver.cc):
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
  // F_B1 = sqrt(3) tau0 V_b / l0 with neck length l0 = paste_sum at formation (model.md §2),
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
Vec3 bingham_hooke_force_N(const BinghamHookeParams& p, const Vec3& normal, const Vec3& v_t_m_per_s,
                           double dt_s, double normal_force_N, double mu, Vec3& shear_force_N);

// Rotate a stored tangential force into the plane normal to `normal`, keeping its magnitude.
Vec3 rotate_into_plane(const Vec3& f, const Vec3& normal);

// Benchmark law (B1/B2): F_n = max(k_n delta - c_n dS/dt, 0); tangential spring k_t with
// history, no tangential dashpot, |F_t| <= mu F_n.
double linear_hooke_normal_N(double k_n, double c_n, double overlap_m, double gap_rate_m_per_s);
Vec3 linear_hooke_tangential_N(double k_t, double mu, const Vec3& normal, const Vec3& v_t_m_per_s,
                               double dt_s, double normal_force_N, Vec3& shear_force_N);

// Kelvin constants from a contact time t_c and restitution e for the effective mass m*
// (model.md §2): k = m*(pi^2 + ln^2 e)/t_c^2, C = -2 m* ln e / t_c.
KelvinParams kelvin_from_restitution(double effective_mass_kg, double contact_time_s, double restitution);
// Restitution of a linear Kelvin contact that ends at zero overlap: e = exp(-pi z/sqrt(1-z^2)).
double kelvin_restitution(double effective_mass_kg, const KelvinParams& p);

}  // namespace sfrscc::core
