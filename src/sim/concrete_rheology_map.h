// The map from the concrete's stated rheology (yield stress τ0 [Pa], plastic viscosity μ_p [Pa·s],
// as a concrete rheometer reads them) to the element contact parameters that make the model's
// assembly read them back (docs/rheology.md, "The map").
//
// The map is a committed calibration table (concrete_rheology_map.csv, compiled in; regenerated
// by launch_free_scripts/rheometer.sh --only calibrate from rheometer runs): each row a contact
// set, i.e. the paste bridge's yield stress B (ball_ball.bridge_yield_stress_Pa, which sets the
// bridges' attraction F_B1 = sqrt(3) B V_b / (2 delta_p), core/contact_laws.cc) and the
// element-element normal dashpot C_n (ball_ball.kelvin.c_n_N_s_per_m), and what the rheometer read
// for it (analysis::read_concrete_rheology: the yield stress c at zero effective normal stress and
// the plastic viscosity mu_p). The rows share every other law (the sliders' bond_s, the shear
// dashpot C_s, the Coulomb cap), which the table states and the map applies. Why these two
// controls (docs/rheology.md, "What the rheometer measured" and "The map"): c does not move with
// bond_s, C_s, the cap or B over 5-45 Pa, and mu_p not with C_s. C_n raises both c and mu_p (the
// dashpot acts wherever a bridge holds, and the extrapolation to zero load carries part of its
// stress into c). B, once its attraction is of the order of the contact forces (hundreds of Pa and
// more: F_B1 of 10-50 mN against sigma_n D^2 of about 20 mN), raises the pressure slope and mu_p
// and lowers c; the two controls' effects are independent enough to invert. Over the rows the
// readback is fitted as a plane in the controls,
//     c   = a0 + a1 B + a2 C_n,
//     mu_p = b0 + b1 B + b2 C_n    (least squares over the rows: the measured sensitivities),
// and the stated (tau0, mu_p) is inverted through it. A stated value outside the readbacks the
// table covers, or one whose inversion needs a control outside the rows' range of it (the plane is
// measured there only), is refused with the numbers: the map never clamps nor extrapolates.
// A table whose rows do not resolve the dependence is refused as a whole: each readback must
// change over the rows' range of some control by at least kResolution times the rows' mean error
// (a plane through noise would invert to arbitrary parameters).
// C_n sets the stable time step (core/stable_step.h): the programs compute it from the contact
// laws after the map has set them.
#pragma once

#include <string>
#include <vector>

#include "core/params.h"

namespace sfrscc::sim {

struct ConcreteRheologyRow {
  double bridge_yield_stress_Pa = 0, c_n_N_s_per_m = 0;
  double yield_stress_Pa = 0, yield_stress_se_Pa = 0;
  double pressure_slope = 0;
  double plastic_viscosity_Pa_s = 0, plastic_viscosity_se_Pa_s = 0;
};

struct ConcreteRheologyMap {
  // What every row shares (and the map applies).
  double bond_s_N = 0;        // the element shear laws' slider
  double c_s_N_s_per_m = 0;   // the element shear laws' dashpot
  bool cohesive_shear_cap = true;
  std::vector<ConcreteRheologyRow> rows;
  // The fitted planes (see above).
  double a0 = 0, a1 = 0, a2 = 0, b0 = 0, b1 = 0, b2 = 0;
  // The controls' ranges over the rows.
  double bridge_min_Pa = 0, bridge_max_Pa = 0, c_n_min_N_s_per_m = 0, c_n_max_N_s_per_m = 0;
  // The readbacks the table covers.
  double yield_stress_min_Pa = 0, yield_stress_max_Pa = 0;
  double plastic_viscosity_min_Pa_s = 0, plastic_viscosity_max_Pa_s = 0;
  // Resolution: the largest change of each readback the planes give over the rows' control ranges,
  // against the rows' mean error of that readback.
  static constexpr double kResolution = 2.0;
  double yield_stress_effect_Pa = 0, yield_stress_error_Pa = 0;
  double plastic_viscosity_effect_Pa_s = 0, plastic_viscosity_error_Pa_s = 0;
  bool resolved() const {
    return yield_stress_effect_Pa >= kResolution * yield_stress_error_Pa &&
           plastic_viscosity_effect_Pa_s >= kResolution * plastic_viscosity_error_Pa_s;
  }

  struct Parameters {
    double bridge_yield_stress_Pa = 0, c_n_N_s_per_m = 0;
  };
  // Throws std::invalid_argument naming the key (contact.concrete_yield_stress_Pa or
  // contact.concrete_plastic_viscosity_Pa_s), the value and the range the table covers, or the
  // table's resolution when it does not resolve its controls.
  Parameters invert(double yield_stress_Pa, double plastic_viscosity_Pa_s) const;
  // The plane's prediction for a parameter pair.
  double yield_stress_Pa(double bridge_Pa, double c_n_N_s_per_m) const { return a0 + a1 * bridge_Pa + a2 * c_n_N_s_per_m; }
  double plastic_viscosity_Pa_s(double bridge_Pa, double c_n_N_s_per_m) const {
    return b0 + b1 * bridge_Pa + b2 * c_n_N_s_per_m;
  }
};

// Parses a table in the committed format: '#' comment lines, a header line naming the columns,
// one row per line. Throws std::invalid_argument naming the line for a malformed table, rows
// that disagree on the shared laws, or fewer than three rows spanning both controls.
ConcreteRheologyMap parse_concrete_rheology_map(const std::string& csv_text, const std::string& origin);
// The committed table, parsed once.
const ConcreteRheologyMap& concrete_rheology_map();
// The compiled-in text of the committed table.
const char* concrete_rheology_map_csv();

// Applies the stated concrete rheology to the contact laws through the map: the bridge's τ0 and the
// element-element C_n (in place of the scenario's), bond_s and C_s of the element-element and
// element-formwork shear laws, the Coulomb cap. The element-formwork normal law keeps the
// scenario's values (the rheometer's plates are elements: the table does not measure it).
void apply_concrete_rheology(const ConcreteRheologyMap& map, double yield_stress_Pa, double plastic_viscosity_Pa_s,
                             core::SfrsccContactParams& p);

}  // namespace sfrscc::sim
