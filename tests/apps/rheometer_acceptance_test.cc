// The concrete rheology map end to end (docs/rheology.md, "The map"): two stated concrete
// rheologies inside the committed calibration table go through the scenario's contact.concrete_*
// keys, the map and the engine's configuration into a short run of the map's 5 D cell, and the
// rheometer must read them back in the order and by the amount the table predicts.
//
// Why not the acceptance bands themselves: the table's readbacks come from 36 strain units per
// pair (two normal stresses, three rates, 3-7 min on one core); a test of a minute shears a tenth
// of that, at one normal stress. What it can check is the map's lever: the pair the table puts
// higher in the plastic viscosity reads a higher stress at each rate, by about the table's
// difference, and a steeper flow curve. A map with swapped or reversed controls, or one that
// does not reach the laws, fails it.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "core/stable_step.h"
#include "sim/cast.h"
#include "sim/concrete_rheology_map.h"
#include "sim/rheometer.h"

namespace sfrscc::sim {
namespace {

std::string shipped_rheometer_yaml() {
  std::ifstream in(std::string(SFRSCC_SCENARIO_DIR) + "/rheometer.yaml");
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// The shipped rheometer scenario with the concrete's stated rheology in place of the paste's
// inputs, in the map's 5 D cell at one normal stress and two rates, 2 strain units each.
io::Scenario stated_scenario(double tau0_Pa, double mu_p_Pa_s) {
  std::string text = shipped_rheometer_yaml();
  const size_t at = text.find("  paste_yield_stress_Pa:");
  const size_t end = text.find("  ball_ball:", at);
  text.replace(at, end - at,
               "  concrete_yield_stress_Pa: " + std::to_string(tau0_Pa) + "\n  concrete_plastic_viscosity_Pa_s: " +
                   std::to_string(mu_p_Pa_s) + "\n");
  io::Scenario s = io::parse_scenario(text, "stated.yaml");
  io::RheometerSection& r = *s.rheometer;
  r.normal_stresses_Pa = {100.0};
  r.shear_rates_1_per_s = {2.0, 1.0};
  r.strain_per_point = 2.0;
  r.transient_strain = 0.5;
  r.cell_width_diameters = 5;
  r.cell_height_diameters = 5;
  return s;
}

TEST(RheometerAcceptance, StatedPairsReadBackInTheTablesOrder) {
  const ConcreteRheologyMap& m = concrete_rheology_map();
  if (!m.resolved()) {
    // Then every stated value is refused before a step, with the reason.
    try {
      run_rheometer(stated_scenario(0.5 * (m.yield_stress_min_Pa + m.yield_stress_max_Pa),
                                    0.5 * (m.plastic_viscosity_min_Pa_s + m.plastic_viscosity_max_Pa_s)));
      ADD_FAILURE() << "an unresolved table ran";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("does not resolve"), std::string::npos) << e.what();
    }
    return;
  }
  // Two pairs the table's plane gives at the middle of its bridge range, a sixth of the C_n range
  // in from either end: inside the table by construction.
  const double b = 0.5 * (m.bridge_min_Pa + m.bridge_max_Pa);
  const double span = m.c_n_max_N_s_per_m - m.c_n_min_N_s_per_m;
  const double c_lo = m.c_n_min_N_s_per_m + span / 6, c_hi = m.c_n_max_N_s_per_m - span / 6;
  struct Pair {
    double tau0, mu_p;
  };
  const Pair lo{m.yield_stress_Pa(b, c_lo), m.plastic_viscosity_Pa_s(b, c_lo)};
  const Pair hi{m.yield_stress_Pa(b, c_hi), m.plastic_viscosity_Pa_s(b, c_hi)};
  // The pair higher in mu_p is the reference of the check below.
  const bool hi_is_higher = hi.mu_p > lo.mu_p;
  const Pair& up = hi_is_higher ? hi : lo;
  const Pair& down = hi_is_higher ? lo : hi;
  omp_set_num_threads(1);
  RheometerResult run[2];
  const Pair* pairs[2] = {&down, &up};
  for (int i = 0; i < 2; ++i) {
    SCOPED_TRACE("tau0 " + std::to_string(pairs[i]->tau0) + " Pa, mu_p " + std::to_string(pairs[i]->mu_p) + " Pa s");
    const io::Scenario s = stated_scenario(pairs[i]->tau0, pairs[i]->mu_p);
    // The map's inversion returns the controls the pair was made from, and the engine runs them.
    const ConcreteRheologyMap::Parameters q =
        m.invert(*s.contact.concrete_yield_stress_Pa, *s.contact.concrete_plastic_viscosity_Pa_s);
    ASSERT_NEAR(q.bridge_yield_stress_Pa, b, 1e-6 * b);
    ASSERT_NEAR(q.c_n_N_s_per_m, (pairs[i] == &hi) ? c_hi : c_lo, 1e-6 * c_hi);
    // The engine gets them: the configuration the rheometer builds from the scenario.
    EXPECT_EQ(world_config_from(s, core::ElementSet{}, 1.0).sfrscc.ball_ball.kelvin.c_n_N_s_per_m, q.c_n_N_s_per_m);
    run[i] = run_rheometer(s);
    ASSERT_EQ(run[i].points.size(), 2u);
  }
  // C_n sets the stable step: the larger C_n runs the shorter step.
  EXPECT_EQ(run[0].time_step_s > run[1].time_step_s, hi_is_higher);
  // The table's difference at zero effective normal stress, per rate; at 100 Pa the pressure
  // terms (m sigma_n, k sigma_n gamma_dot) add to it, so the reading must be at least half of it
  // and at most three times, beyond three combined errors.
  for (int p = 0; p < 2; ++p) {
    const analysis::FlowPoint& d = run[0].points[p].flow;
    const analysis::FlowPoint& u = run[1].points[p].flow;
    const double rate = d.shear_rate_1_per_s;
    const double predicted = (up.tau0 - down.tau0) + (up.mu_p - down.mu_p) * rate;
    const double read = u.shear_stress_Pa - d.shear_stress_Pa;
    const double se = std::hypot(u.shear_stress_se_Pa, d.shear_stress_se_Pa);
    const std::string reading = "rate " + std::to_string(rate) + " 1/s: table " + std::to_string(predicted) + " Pa, read " +
                                std::to_string(read) + " +- " + std::to_string(se) + " Pa";
    std::printf("%s\n", reading.c_str());
    SCOPED_TRACE(reading);
    EXPECT_GT(read, 3 * se);
    EXPECT_GT(read, 0.5 * predicted - 3 * se);
    EXPECT_LT(read, 3.0 * predicted + 3 * se);
  }
  // The flow curve is steeper for the higher mu_p.
  auto slope = [](const RheometerResult& r) {
    return (r.points[0].flow.shear_stress_Pa - r.points[1].flow.shear_stress_Pa) /
           (r.points[0].flow.shear_rate_1_per_s - r.points[1].flow.shear_rate_1_per_s);
  };
  EXPECT_GT(slope(run[1]), slope(run[0]));
}

}  // namespace
}  // namespace sfrscc::sim
