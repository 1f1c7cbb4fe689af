// Parameters of the contact laws (reference paper Table 3 and Fig. 5) and of the plain
// benchmark law (B1/B2). Plain data, SI units; derived quantities live in contact_laws.h.
#pragma once

namespace sfrscc::core {

// Normal Kelvin element: spring k_n parallel to dashpot C_n, F = k_n*overlap - C_n*dS/dt.
struct KelvinParams {
  double k_n_N_per_m = 1.0e4;
  double c_n_N_s_per_m = 0.5;
};

// Fig. 5 element–element normal law (zones A–F). The Kelvin part acts in B (paste layers
// pressed together); A adds the aggregate stiffness; C–E is the paste bridge.
struct SixZoneParams {
  KelvinParams kelvin{};
  // Zone A (cores touch, S_n < 0): aggregate stiffness added on top of the paste force, k_a >> k_n.
  double k_aggregate_N_per_m = 1.0e5;
  // Paste bridge levels from a yield-stress neck (model.md §2): F ~ sqrt(3)*tau0*V_b/l(S_n),
  // V_b = bridge_volume_fraction * (shell volume_i + shell volume_j), rupture at
  // S_rup = 2*delta_p + V_b^(1/3). A non-positive bridge_peak_force_N takes F_B1 from the formula.
  double bridge_yield_stress_Pa = 30.0;
  double bridge_volume_fraction = 0.05;
  double bridge_peak_force_N = -1.0;  // F_B1 override (N), <= 0: from the neck formula
  double bridge_tail_ratio = 0.5;     // F_B2 / F_B1 (the level where the decay turns into the tail)
  double bridge_plateau_fraction = 0.1;  // zone C length / (S_rup - 2 delta_p)
  double bridge_tail_start_fraction = 0.6;  // (S_D - 2 delta_p) / (S_rup - 2 delta_p)
};

// Bingham normal element (fibre contacts): slider (bond_n) parallel to dashpot C_n, with a stiff
// numerical spring k_num in series, integrated by return mapping. It acts in the paste between
// the surfaces: for ball–clump the element's paste layer, for clump–clump and clump–wall a paste
// film of thickness paste_film_m around the steel. Behind the paste is a hard limit (the
// element's aggregate core, the other steel wire, the formwork) with stiffness k_hard, so
// fibres never pass through aggregates, each other or the mould.
struct BinghamParams {
  double bond_n_N = 5.0e-5;
  double c_n_N_s_per_m = 0.02;
  double k_num_N_per_m = 2.0e3;
  // Fraction of bond_n the contact can carry in tension before it lets go (paste adhesion).
  // 0: compression only (steel against formwork or steel).
  double tension_fraction = 0.0;
  double paste_film_m = 0.0;      // clump–clump, clump–wall: paste film (ball–clump: the layer)
  double k_hard_N_per_m = 2.0e4;  // hard limit behind the paste
};

// Bingham-Hooke tangential element: spring k_s in series with (slider bond_s || dashpot C_s),
// capped by the Coulomb criterion |F_t| <= mu |F_n| (paper §4.3).
struct BinghamHookeParams {
  double k_s_N_per_m = 5.0e3;
  double c_s_N_s_per_m = 0.2;
  double bond_s_N = 3.0e-3;
};

// The mortar between the elements as a drag field on the fibres (core/mortar.h; not in the
// paper's Table 3: the elements' shells hold 45 % of the volume against 85 % mortar).
// viscosity_Pa_s = 0: off (the paper's model).
struct MortarDragParams {
  double viscosity_Pa_s = 0.0;
  double cell_m = 0.0;               // field grid spacing; <= 0: the elements' mean outer diameter
  double full_solid_fraction = 0.5;  // element volume fraction from which the drag is full
  int samples_per_fibre = 9;         // points along the fibre (ends included)
};

// The full SFRSCC parameter set: one entry per pair class of Table 3.
struct SfrsccContactParams {
  SixZoneParams ball_ball{};
  KelvinParams ball_wall{1.0e4, 0.7};
  BinghamParams ball_clump{5.0e-5, 0.02, 2.0e3, 1.0, 0.0, 1.0e4};
  BinghamParams clump_clump{2.0e-5, 0.01, 2.0e3, 0.0, 0.25e-3, 5.0e3};
  BinghamParams clump_wall{2.0e-5, 0.01, 2.0e3, 0.0, 0.25e-3, 1.0e4};
  BinghamHookeParams tangential_ball_ball{};
  BinghamHookeParams tangential_ball_clump{2.0e3, 0.02, 3.0e-5};
  BinghamHookeParams tangential_clump_clump{2.0e3, 0.01, 1.0e-5};
  BinghamHookeParams tangential_ball_wall{5.0e3, 0.2, 3.0e-3};
  BinghamHookeParams tangential_clump_wall{2.0e3, 0.01, 1.0e-5};
  // Coulomb friction (paper §4.3): inner phases (cores, steel) touching / only outer (paste).
  double mu_inner = 0.7;
  double mu_outer = 0.5;
  MortarDragParams mortar_drag{};
};

// Plain linear spring-dashpot + Coulomb law of the benchmark cases B1/B2 (every pair and wall):
// F_n = max(k_n*delta - c_n*v_n, 0), tangential spring k_t with history, |F_t| <= mu F_n.
struct LinearHookeParams {
  double k_n_N_per_m = 1.0e4;
  double k_t_N_per_m = 1.0e4 * 2.0 / 7.0;
  double mu = 0.5;
  // Absolute normal damping per pair class (N s/m), indexed by PairClass.
  double c_n_N_s_per_m[5] = {0, 0, 0, 0, 0};
};

enum class ContactModel { kSfrscc, kLinearHooke };

}  // namespace sfrscc::core
