#include "core/contact_laws.h"

#include <algorithm>
#include <cmath>

namespace sfrscc::core {

const char* pair_class_name(PairClass c) {
  switch (c) {
    case PairClass::kBallBall: return "ball-ball";
    case PairClass::kBallClump: return "ball-clump";
    case PairClass::kClumpClump: return "clump-clump";
    case PairClass::kBallWall: return "ball-wall";
    case PairClass::kClumpWall: return "clump-wall";
  }
  return "?";
}

namespace {
double shell_volume_m3(double core_radius_m, double outer_radius_m) {
  return 4.0 / 3.0 * kPi * (std::pow(outer_radius_m, 3) - std::pow(core_radius_m, 3));
}
}  // namespace

SixZoneLaw SixZoneLaw::resolve(const SixZoneParams& p, double rci, double roi, double rcj, double roj) {
  SixZoneLaw z;
  z.paste_sum_m = (roi - rci) + (roj - rcj);
  z.k_n_N_per_m = p.kelvin.k_n_N_per_m;
  z.c_n_N_s_per_m = p.kelvin.c_n_N_s_per_m;
  z.k_a_N_per_m = p.k_aggregate_N_per_m;
  const double bridge_volume_m3 = p.bridge_volume_fraction * (shell_volume_m3(rci, roi) + shell_volume_m3(rcj, roj));
  const double neck_length_m = std::max(z.paste_sum_m, 1e-6);
  double f_b1 = p.bridge_peak_force_N > 0 ? p.bridge_peak_force_N
                                          : std::sqrt(3.0) * p.bridge_yield_stress_Pa * bridge_volume_m3 / neck_length_m;
  // The equilibrium gap S_0 = paste_sum - F_B1/k_n must stay inside zone B (S_0 > 0).
  f_b1 = std::min(f_b1, 0.9 * z.k_n_N_per_m * z.paste_sum_m);
  z.f_b1_N = std::max(f_b1, 0.0);
  z.f_b2_N = p.bridge_tail_ratio * z.f_b1_N;
  z.rest_gap_m = z.paste_sum_m - z.f_b1_N / z.k_n_N_per_m;
  const double bridge_span_m = std::cbrt(bridge_volume_m3);
  z.s_rup_m = z.paste_sum_m + bridge_span_m;
  z.s_c_m = z.paste_sum_m + p.bridge_plateau_fraction * bridge_span_m;
  z.s_d_m = z.paste_sum_m + p.bridge_tail_start_fraction * bridge_span_m;
  return z;
}

double SixZoneLaw::elastic_force_N(double s, bool bridged) const {
  if (s < 0.0) return k_n_N_per_m * (rest_gap_m - s) - k_a_N_per_m * s;        // A
  if (s < paste_sum_m) return k_n_N_per_m * (rest_gap_m - s);                  // B
  if (!bridged || s >= s_rup_m) return 0.0;                                     // F (or no bridge)
  if (s < s_c_m) return -f_b1_N;                                                // C: plateau
  if (s < s_d_m) return -(f_b1_N + (f_b2_N - f_b1_N) * (s - s_c_m) / (s_d_m - s_c_m));  // D: decay
  return -f_b2_N * (s_rup_m - s) / (s_rup_m - s_d_m);                           // E: tail
}

double SixZoneLaw::force_N(double s, double rate, uint8_t& bridge) const {
  // Bridge memory: a broken bridge forms again only after paste contact (S <= paste_sum).
  if (s <= paste_sum_m && f_b1_N > 0.0) bridge = 1;
  if (s >= s_rup_m) bridge = 0;
  const bool bridged = bridge != 0;
  const bool dashpot_acts = s < paste_sum_m || (bridged && s < s_rup_m);
  return elastic_force_N(s, bridged) - (dashpot_acts ? c_n_N_s_per_m * rate : 0.0);
}

double kelvin_wall_force_N(const KelvinParams& p, double k_a, double paste_gap_m, double core_gap_m, double rate) {
  if (paste_gap_m >= 0.0) return 0.0;
  double f = -p.k_n_N_per_m * paste_gap_m - p.c_n_N_s_per_m * rate;
  if (core_gap_m < 0.0) f -= k_a * core_gap_m;
  return f;
}

double bingham_normal_force_N(const BinghamParams& p, double overlap_m, double dt_s, double& plastic_m) {
  const double k = p.k_num_N_per_m;
  const double trial = k * (overlap_m - plastic_m);
  const double tension_limit = p.tension_fraction * p.bond_n_N;
  double f = trial;
  // Implicit (backward Euler) flow of the slider || dashpot unit: unconditionally stable.
  const double flexibility = 1.0 / (k + p.c_n_N_s_per_m / dt_s);
  if (trial > p.bond_n_N) {
    const double du = (trial - p.bond_n_N) * flexibility;
    plastic_m += du;
    f = trial - k * du;
  } else if (trial < -tension_limit) {
    if (p.tension_fraction <= 0.0) {
      // No adhesion: the paste lets go, the slider follows the surface.
      plastic_m = overlap_m;
      f = 0.0;
    } else {
      const double du = (trial + tension_limit) * flexibility;
      plastic_m += du;
      f = trial - k * du;
    }
  }
  return f;
}

Vec3 rotate_into_plane(const Vec3& f, const Vec3& n) {
  const double mag2 = f.squaredNorm();
  if (mag2 == 0.0) return f;
  Vec3 t = f - n * n.dot(f);
  const double t2 = t.squaredNorm();
  if (t2 == 0.0) return Vec3::Zero();
  return t * std::sqrt(mag2 / t2);
}

Vec3 bingham_hooke_force_N(const BinghamHookeParams& p, const Vec3& n, const Vec3& v_t, double dt_s, double f_n,
                           double mu, Vec3& shear) {
  Vec3 f = rotate_into_plane(shear, n) - p.k_s_N_per_m * dt_s * v_t;
  const double mag = f.norm();
  if (mag > p.bond_s_N) {
    // Return mapping of (slider || dashpot) in series with the spring:
    // |F| = (|F*| + lambda bond_s) / (1 + lambda), lambda = k_s dt / C_s (C_s = 0: pure slider).
    const double target = p.c_s_N_s_per_m > 0.0
                              ? (mag + p.k_s_N_per_m * dt_s / p.c_s_N_s_per_m * p.bond_s_N) /
                                    (1.0 + p.k_s_N_per_m * dt_s / p.c_s_N_s_per_m)
                              : p.bond_s_N;
    f *= target / mag;
  }
  const double cap = mu * std::abs(f_n);
  const double mag2 = f.norm();
  if (mag2 > cap) f *= (mag2 > 0.0 ? cap / mag2 : 0.0);
  shear = f;
  return f;
}

double linear_hooke_normal_N(double k_n, double c_n, double overlap_m, double rate) {
  if (overlap_m <= 0.0) return 0.0;
  return std::max(k_n * overlap_m - c_n * rate, 0.0);
}

Vec3 linear_hooke_tangential_N(double k_t, double mu, const Vec3& n, const Vec3& v_t, double dt_s, double f_n,
                               Vec3& shear) {
  Vec3 f = rotate_into_plane(shear, n) - k_t * dt_s * v_t;
  const double cap = mu * f_n;
  const double mag = f.norm();
  if (mag > cap) f *= (mag > 0.0 ? cap / mag : 0.0);
  shear = f;
  return f;
}

KelvinParams kelvin_from_restitution(double m, double t_c, double e) {
  const double ln_e = std::log(e);
  return KelvinParams{m * (kPi * kPi + ln_e * ln_e) / (t_c * t_c), -2.0 * m * ln_e / t_c};
}

double kelvin_restitution(double m, const KelvinParams& p) {
  const double zeta = p.c_n_N_s_per_m / (2.0 * std::sqrt(m * p.k_n_N_per_m));
  return std::exp(-kPi * zeta / std::sqrt(1.0 - zeta * zeta));
}

}  // namespace sfrscc::core
