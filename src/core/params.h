// Parameters of the contact laws (reference paper Table 3 and Fig. 5) and of the plain
// benchmark law (B1/B2). Plain data, SI units; derived quantities live in contact_laws.h.
//
// Each parameter is declared once, here: its default is the member initializer, and the
// declare_params() function below its struct gives its scenario key (the file unit in the name),
// that unit, its allowed range and one line of doc. The scenario reader and writer, scenario
// equality, the error messages and docs/scenario.md all walk these declarations (io/scenario.cc),
// so a new contact parameter is one member and one declaration line. The declarations are plain
// data handed to a visitor: nothing here knows YAML.
#pragma once

#include <limits>

namespace sfrscc::core {

// ---------------------------------------------------------------- declaration vocabulary

// The unit a parameter has in a scenario file (its key ends in it); the value in the struct is
// SI. kNone: dimensionless or an integer count.
enum class ParamUnit {
  kNone,
  kMillimetre,
  kMillimetrePerSecond,
  kLitre,
  kLitrePerSecond,
  kDegree,
  kSecond,
  kKgPerM3,
  kNewton,
  kNPerM,
  kNsPerM,
  kPascal,
  kPascalSecond,
  kJoule,
};

// Allowed values, in file units: [lo, hi], or open at an end. For integers an infinite hi
// stands for the largest value of the member's type.
struct ParamRange {
  double lo = 0.0;
  double hi = 0.0;
  bool lo_open = false;
  bool hi_open = false;
};
constexpr ParamRange closed_range(double lo, double hi) { return {lo, hi, false, false}; }
constexpr ParamRange above_range(double lo, double hi) { return {lo, hi, true, false}; }  // (lo, hi]
constexpr ParamRange open_range(double lo, double hi) { return {lo, hi, true, true}; }
constexpr ParamRange below_range(double lo, double hi) { return {lo, hi, false, true}; }  // [lo, hi)
constexpr double kNoLimit = std::numeric_limits<double>::infinity();

// One parameter: scenario key, file unit, allowed range, one line of doc; required keys have
// no default a file may omit.
struct Param {
  const char* key;
  ParamUnit unit;
  ParamRange range;
  const char* doc;
  bool required = false;
};
// A nested mapping of the scenario file (one struct member holding other parameters).
struct ParamSection {
  const char* key;
  const char* doc;
  bool required = false;
};

// Ranges shared by the laws: positive stiffness, non-negative dashpots and bonds, with generous
// upper bounds that only catch unit slips (N/m given for kN/m, ...).
constexpr ParamRange kStiffnessRange = above_range(0.0, 1.0e12);
constexpr ParamRange kDampingRange = closed_range(0.0, 1.0e6);
constexpr ParamRange kBondRange = closed_range(0.0, 1.0e6);
constexpr ParamRange kFractionRange = closed_range(0.0, 1.0);
constexpr ParamRange kFrictionRange = closed_range(0.0, 10.0);

// Normal Kelvin element: spring k_n parallel to dashpot C_n, F = k_n*overlap - C_n*dS/dt.
struct KelvinParams {
  double k_n_N_per_m = 1.0e4;
  double c_n_N_s_per_m = 0.5;
};
template <class V>
void declare_params(V& v, const KelvinParams*) {
  using P = KelvinParams;
  v.number(&P::k_n_N_per_m, {"k_n_N_per_m", ParamUnit::kNPerM, kStiffnessRange, "spring k_n"});
  v.number(&P::c_n_N_s_per_m, {"c_n_N_s_per_m", ParamUnit::kNsPerM, kDampingRange, "dashpot C_n"});
}

// The other form a scenario may give a Kelvin law in: a contact time and a restitution
// coefficient, turned into k_n and C_n for the pair's effective mass m* once the elements are
// known (kelvin_from_restitution, contact_laws.h: k = m*(pi^2 + ln^2 e)/t_c^2, C = -2 m* ln e/t_c).
struct KelvinTiming {
  double contact_time_s = 0.0;
  double restitution = 0.0;
};
template <class V>
void declare_params(V& v, const KelvinTiming*) {
  using P = KelvinTiming;
  v.number(&P::contact_time_s, {"contact_time_s", ParamUnit::kSecond, above_range(0.0, 10.0),
                                "contact time t_c of the mean element (instead of k_n, C_n)", true});
  v.number(&P::restitution, {"restitution", ParamUnit::kNone, above_range(0.0, 1.0),
                             "restitution coefficient e of the mean element (with contact_time_s)", true});
}

// Fig. 5 element–element normal law (zones A–F). The Kelvin part acts in B (paste layers
// pressed together); A adds the aggregate stiffness; C–E is the paste bridge.
struct SixZoneParams {
  KelvinParams kelvin{};
  // Zone A (cores touch, S_n < 0): aggregate stiffness added on top of the paste force, k_a >> k_n.
  double k_aggregate_N_per_m = 1.0e5;
  // Paste bridge levels from a yield-stress neck (docs/model.md §2): F ~ sqrt(3)*tau0*V_b/l(S_n),
  // V_b = bridge_volume_fraction * (shell volume_i + shell volume_j), rupture at
  // S_rup = 2*delta_p + V_b^(1/3). A non-positive bridge_peak_force_N takes F_B1 from the formula.
  double bridge_yield_stress_Pa = 30.0;
  double bridge_volume_fraction = 0.05;
  double bridge_peak_force_N = -1.0;  // F_B1 override (N), <= 0: from the neck formula
  double bridge_tail_ratio = 0.5;     // F_B2 / F_B1 (the level where the decay turns into the tail)
  double bridge_plateau_fraction = 0.1;  // zone C length / (S_rup - 2 delta_p)
  double bridge_tail_start_fraction = 0.6;  // (S_D - 2 delta_p) / (S_rup - 2 delta_p)
};
template <class V>
void declare_params(V& v, const SixZoneParams*) {
  using P = SixZoneParams;
  v.kelvin(&P::kelvin, {"kelvin", "zone B (paste layers pressed together): Kelvin law"});
  v.number(&P::k_aggregate_N_per_m, {"k_aggregate_N_per_m", ParamUnit::kNPerM, kStiffnessRange,
                                     "zone A (cores touch): aggregate stiffness added, k_a >> k_n"});
  v.number(&P::bridge_yield_stress_Pa, {"bridge_yield_stress_Pa", ParamUnit::kPascal, closed_range(0.0, 1.0e6),
                                        "tau0 of the paste bridge (zones C-E)"});
  v.number(&P::bridge_volume_fraction, {"bridge_volume_fraction", ParamUnit::kNone, above_range(0.0, 1.0),
                                        "bridge volume / both shells' volume"});
  v.number(&P::bridge_peak_force_N, {"bridge_peak_force_N", ParamUnit::kNewton, closed_range(-1.0e6, 1.0e6),
                                     "F_B1; <= 0 takes it from the neck formula"});
  v.number(&P::bridge_tail_ratio, {"bridge_tail_ratio", ParamUnit::kNone, kFractionRange, "F_B2 / F_B1"});
  v.number(&P::bridge_plateau_fraction, {"bridge_plateau_fraction", ParamUnit::kNone, below_range(0.0, 1.0),
                                         "zone C length / (S_rup - 2 delta_p)"});
  v.number(&P::bridge_tail_start_fraction, {"bridge_tail_start_fraction", ParamUnit::kNone, open_range(0.0, 1.0),
                                            "(S_D - 2 delta_p) / (S_rup - 2 delta_p)"});
  // Zone C (the plateau) must end before zone E (the tail) starts, else the law has no zone D.
  v.less(&P::bridge_plateau_fraction, &P::bridge_tail_start_fraction, "zone C ends before E");
}

// Bingham normal element (fibre contacts): slider (bond_n) parallel to dashpot C_n, with a stiff
// numerical spring k_num in series, integrated by return mapping. It acts in the paste between
// the surfaces: for ball–clump the element's paste layer, for clump–clump and clump–wall a paste
// film of thickness paste_film_m around the steel. Behind the paste is a hard limit (the
// element's aggregate core, the other steel wire, the formwork) with stiffness k_hard and its
// own dashpot c_hard, so fibres never pass through aggregates, each other or the mould. C_n is
// the paste's (implicit in the return mapping, any value is stable); c_hard is explicit, and
// k_hard and c_hard, and for clump–clump and clump–wall k_num, are shared among the fibre's
// member contacts at the limit (core/pair_laws.h).
struct BinghamParams {
  double bond_n_N = 5.0e-5;
  double c_n_N_s_per_m = 0.02;
  double k_num_N_per_m = 2.0e3;
  // Fraction of bond_n the contact can carry in tension before it lets go (paste adhesion).
  // 0: compression only (steel against formwork or steel).
  double tension_fraction = 0.0;
  double paste_film_m = 0.0;      // clump–clump, clump–wall: paste film (ball–clump: the layer)
  double k_hard_N_per_m = 2.0e4;  // hard limit behind the paste
  double c_hard_N_s_per_m = 0.02; // its dashpot
};
template <class V>
void declare_params(V& v, const BinghamParams*) {
  using P = BinghamParams;
  v.number(&P::bond_n_N, {"bond_n_N", ParamUnit::kNewton, kBondRange, "yield force of the slider"});
  v.number(&P::c_n_N_s_per_m, {"c_n_N_s_per_m", ParamUnit::kNsPerM, kDampingRange,
                               "dashpot of the paste (parallel to the slider)"});
  v.number(&P::k_num_N_per_m, {"k_num_N_per_m", ParamUnit::kNPerM, kStiffnessRange,
                               "stiff numerical spring in series (return mapping)"});
  v.number(&P::tension_fraction, {"tension_fraction", ParamUnit::kNone, kFractionRange,
                                  "share of bond_n carried in tension (0: compression only)"});
  v.number(&P::paste_film_m, {"paste_film_mm", ParamUnit::kMillimetre, closed_range(0.0, 50.0),
                              "paste film around the steel (ball-clump: the element's layer instead)"});
  v.number(&P::k_hard_N_per_m, {"k_hard_N_per_m", ParamUnit::kNPerM, kStiffnessRange,
                                "hard limit behind the paste (core, other wire, formwork)"});
  v.number(&P::c_hard_N_s_per_m, {"c_hard_N_s_per_m", ParamUnit::kNsPerM, kDampingRange,
                                  "dashpot of the hard limit"});
}

// Bingham-Hooke tangential element: spring k_s in series with (slider bond_s || dashpot C_s),
// capped by the Coulomb criterion |F_t| <= mu |F_n| (paper §4.3).
struct BinghamHookeParams {
  double k_s_N_per_m = 5.0e3;
  double c_s_N_s_per_m = 0.2;
  double bond_s_N = 3.0e-3;
};
template <class V>
void declare_params(V& v, const BinghamHookeParams*) {
  using P = BinghamHookeParams;
  v.number(&P::k_s_N_per_m, {"k_s_N_per_m", ParamUnit::kNPerM, kStiffnessRange, "spring k_s"});
  v.number(&P::c_s_N_s_per_m, {"c_s_N_s_per_m", ParamUnit::kNsPerM, kDampingRange, "dashpot C_s"});
  v.number(&P::bond_s_N, {"bond_s_N", ParamUnit::kNewton, kBondRange, "yield force of the slider"});
}

// The mortar between the elements as a drag field on the fibres (core/mortar.h; not in the
// paper's Table 3: the elements' shells hold 45 % of the volume against 85 % mortar).
// viscosity_Pa_s = 0: off (the paper's model).
struct MortarDragParams {
  double viscosity_Pa_s = 0.0;
  double cell_m = 0.0;               // field grid spacing; <= 0: the elements' mean outer diameter
  double full_solid_fraction = 0.5;  // element volume fraction from which the drag is full
  int samples_per_fibre = 9;         // points along the fibre (ends included)
};
template <class V>
void declare_params(V& v, const MortarDragParams*) {
  using P = MortarDragParams;
  v.number(&P::viscosity_Pa_s, {"viscosity_Pa_s", ParamUnit::kPascalSecond, closed_range(0.0, 1.0e6),
                                "slender-body drag 4 pi mu/(ln(2L/d) + 0.5) per length; 0: off"});
  v.number(&P::cell_m, {"cell_mm", ParamUnit::kMillimetre, closed_range(0.0, 1000.0),
                        "field grid spacing; 0: the elements' mean outer diameter"});
  v.number(&P::full_solid_fraction, {"full_solid_fraction", ParamUnit::kNone, above_range(0.0, 2.0),
                                     "element volume fraction from which the drag is full"});
  v.integer(&P::samples_per_fibre, {"samples_per_fibre", ParamUnit::kNone, closed_range(2, 100000),
                                    "points along the fibre where the field is sampled"});
}

// The full SFRSCC parameter set: one entry per pair class of Table 3.
struct SfrsccContactParams {
  SixZoneParams ball_ball{};
  KelvinParams ball_wall{1.0e4, 0.7};
  BinghamParams ball_clump{5.0e-5, 0.02, 2.0e3, 1.0, 0.0, 1.0e4, 0.02};
  BinghamParams clump_clump{2.0e-5, 0.01, 2.0e3, 0.0, 0.25e-3, 5.0e3, 0.01};
  BinghamParams clump_wall{2.0e-5, 0.01, 2.0e3, 0.0, 0.25e-3, 1.0e4, 0.01};
  BinghamHookeParams tangential_ball_ball{};
  BinghamHookeParams tangential_ball_clump{2.0e3, 0.02, 3.0e-5};
  BinghamHookeParams tangential_clump_clump{2.0e3, 0.01, 1.0e-5};
  BinghamHookeParams tangential_ball_wall{5.0e3, 0.2, 3.0e-3};
  BinghamHookeParams tangential_clump_wall{2.0e3, 0.01, 1.0e-5};
  // Coulomb friction (paper §4.3): inner phases (cores, steel) touching / only outer (paste).
  double mu_inner = 0.7;
  double mu_outer = 0.5;
  // The cap of every Bingham-Hooke element (docs/model.md §2.5): false, the paper's literal
  // |F_t| <= mu |F_n| (a contact at F_n = 0 has no shear strength); true, the cohesive form
  // |F_t| <= bond_s + mu max(F_n, 0) (the paste's cohesion carries shear at zero normal force).
  bool cohesive_shear_cap = false;
  MortarDragParams mortar_drag{};
};
template <class V>
void declare_params(V& v, const SfrsccContactParams*) {
  using P = SfrsccContactParams;
  v.section(&P::ball_ball, {"ball_ball", "element-element: Fig. 5 six-zone normal law"});
  v.kelvin(&P::ball_wall, {"ball_wall", "element-formwork: Kelvin law"});
  v.section(&P::ball_clump, {"ball_clump", "element-fibre: Bingham normal law (hard limit: the core)"});
  v.section(&P::clump_clump, {"clump_clump", "fibre-fibre: Bingham normal law (hard limit: the other wire)"});
  v.section(&P::clump_wall, {"clump_wall", "fibre-formwork: Bingham normal law (hard limit: the formwork)"});
  v.section(&P::tangential_ball_ball, {"tangential_ball_ball", "element-element: Bingham-Hooke tangential law"});
  v.section(&P::tangential_ball_clump, {"tangential_ball_clump", "element-fibre: Bingham-Hooke tangential law"});
  v.section(&P::tangential_clump_clump, {"tangential_clump_clump", "fibre-fibre: Bingham-Hooke tangential law"});
  v.section(&P::tangential_ball_wall, {"tangential_ball_wall", "element-formwork: Bingham-Hooke tangential law"});
  v.section(&P::tangential_clump_wall, {"tangential_clump_wall", "fibre-formwork: Bingham-Hooke tangential law"});
  v.number(&P::mu_inner, {"mu_inner", ParamUnit::kNone, kFrictionRange, "Coulomb mu where cores or steel touch"});
  v.number(&P::mu_outer, {"mu_outer", ParamUnit::kNone, kFrictionRange, "Coulomb mu where only paste touches"});
  v.flag(&P::cohesive_shear_cap, {"cohesive_shear_cap", ParamUnit::kNone, {},
                                  "tangential cap: false mu abs(F_n) (the paper's), true bond_s + mu max(F_n, 0)"});
  v.section(&P::mortar_drag, {"mortar_drag", "the mortar as a drag field on the fibres (core/mortar.h); not in the paper"});
}

// Plain linear spring-dashpot + Coulomb law of the benchmark cases B1/B2 (every pair and wall):
// F_n = max(k_n*delta - c_n*v_n, 0), tangential spring k_t with history, |F_t| <= mu F_n.
struct LinearHookeParams {
  double k_n_N_per_m = 1.0e4;
  double k_t_N_per_m = 1.0e4 * 2.0 / 7.0;
  double mu = 0.5;
  // Absolute normal damping per pair class (N s/m), indexed by PairClass.
  double c_n_N_s_per_m[5] = {0, 0, 0, 0, 0};
};
template <class V>
void declare_params(V& v, const LinearHookeParams*) {
  using P = LinearHookeParams;
  v.number(&P::k_n_N_per_m, {"k_n_N_per_m", ParamUnit::kNPerM, kStiffnessRange, "normal spring k_n"});
  v.number(&P::k_t_N_per_m, {"k_t_N_per_m", ParamUnit::kNPerM, closed_range(0.0, 1.0e12),
                             "tangential spring k_t (default 2/7 k_n)"});
  v.number(&P::mu, {"mu", ParamUnit::kNone, kFrictionRange, "Coulomb mu"});
  v.numbers(&P::c_n_N_s_per_m, {"c_n_N_s_per_m", ParamUnit::kNsPerM, kDampingRange,
                                "normal dashpot per pair class, in the engine's PairClass order"});
}

enum class ContactModel { kSfrscc, kLinearHooke };

}  // namespace sfrscc::core
