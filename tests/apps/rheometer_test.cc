// The virtual rheometer (sim/rheometer.h): a sheared lattice of elements that reads back the
// stress its contact law predicts, a reduced shear cell whose readings obey the cell's own
// balances, its determinism over thread counts, the program's refusals, and the concrete rheology
// map (its table, inversion and refusals; the readback of a stated rheology: rheometer_acceptance_test).
#include <gtest/gtest.h>
#include <omp.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "analysis/rheology.h"
#include "core/stable_step.h"
#include "core/world.h"
#include "sim/cast.h"
#include "sim/concrete_rheology_map.h"
#include "sim/rheometer.h"
#include "tiny_scenario.h"

namespace sfrscc::sim {
namespace {

using core::Vec3;

// A simple cubic lattice of fixed elements (spacing a, overlap of the pastes 2R − a) in a
// cell periodic in x and y, given the velocities of simple shear u = γ̇ z e_x. Each vertical
// neighbour pair slides at γ̇ a; in steady flow the Bingham-Hooke element carries
// F_t = bond_s + C_s γ̇ a (far below its Coulomb cap here), and the virial gives σ_xz = F_t / a²;
// every neighbour pair, through the periodic faces too, pushes with F_n = k_n (2R − a), so
// σ_xx = σ_yy = σ_zz = −F_n / a².
struct LatticeReading {
  analysis::CellStress stress;
  double f_t_expected_N, f_n_expected_N, a_m;
};

LatticeReading shear_lattice(double bond_s_N, double c_s_N_s_per_m) {
  constexpr int nx = 5, nz = 4;
  constexpr double R = 10e-3, rc = 7e-3, a = 19e-3, rate = 2.0, k_n = 1e4;
  core::WorldConfig cfg;
  cfg.gravity_m_per_s2 = Vec3::Zero();
  cfg.periodic.length_m = Vec3(nx * a, nx * a, 0);
  cfg.sfrscc.ball_ball.kelvin = {k_n, 5.0};
  cfg.sfrscc.ball_ball.bridge_yield_stress_Pa = 0.0;  // no bridge: F_n = k_n (2R − a)
  cfg.sfrscc.tangential_ball_ball = {5e3, c_s_N_s_per_m, bond_s_N};
  core::World w(cfg);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < nx; ++j)
      for (int k = 0; k < nz; ++k) {
        const uint32_t e = w.add_element(Vec3((i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a), rc, R, 0.01);
        w.set_element_fixed(e, true);
      }
  w.set_time_step(2e-5);
  w.set_record_pair_forces(true);
  auto& E = w.elements();
  // The velocities of simple shear on a frozen geometry: the contact laws see the sliding rate
  // γ̇ a of every vertical pair while the lattice keeps its shape (a fixed element does not
  // drift), so the steady force is the law's alone, not mixed with a tilt of the normals.
  for (size_t e = 0; e < E.size(); ++e) E.velocity_m_per_s[e] = Vec3(rate * E.position_m[e].z(), 0, 0);
  w.step(600);
  std::vector<Vec3> f, l, v, x;
  std::vector<double> m;
  for (const auto& pf : w.pair_forces()) {
    f.push_back(pf.force_on_a_N);
    l.push_back(pf.branch_m);
  }
  for (size_t e = 0; e < E.size(); ++e) {
    v.push_back(E.velocity_m_per_s[e]);
    x.push_back(E.position_m[e]);
    m.push_back(E.mass_kg[e]);
  }
  // The volume between the bottom and top layers' centre planes.
  const double volume = cfg.periodic.length_m.x() * cfg.periodic.length_m.y() * (nz - 1) * a;
  const analysis::ShearFlow flow{rate, 0.0};
  // Only the contacts between the layers and within them count, all inside that volume; the
  // kinetic part is zero (the motion is the mean flow).
  LatticeReading r{analysis::cell_stress(f, l, m, v, x, flow, volume), bond_s_N + c_s_N_s_per_m * rate * a,
                   k_n * (2 * R - a), a};
  EXPECT_EQ(f.size(), size_t(nx * nx * (3 * nz - 1)));  // x, y neighbours per layer + between layers
  return r;
}

TEST(RheometerLattice, PureDashpotReadsBackCsTimesRate) {
  const LatticeReading r = shear_lattice(0.0, 0.5);
  const double a2 = r.a_m * r.a_m;
  EXPECT_NEAR(r.stress.shear_stress_Pa(), r.f_t_expected_N / a2, 1e-6 * r.f_t_expected_N / a2);
  // The in-plane neighbour rows (in x, y) sit in layers; the layers' rows are (nz)/(nz - 1) of
  // the vertical contacts per unit of the volume's height.
  EXPECT_NEAR(r.stress.normal_stress_Pa(), r.f_n_expected_N / a2, 1e-6 * r.f_n_expected_N / a2);
  const double layer_rows = 4.0 / 3.0;
  EXPECT_NEAR(-r.stress.total_Pa()(0, 0), layer_rows * r.f_n_expected_N / a2, 1e-6 * r.f_n_expected_N / a2);
  EXPECT_NEAR(-r.stress.total_Pa()(1, 1), layer_rows * r.f_n_expected_N / a2, 1e-6 * r.f_n_expected_N / a2);
}

TEST(RheometerLattice, PureBondReadsBackBondS) {
  const LatticeReading r = shear_lattice(4e-3, 0.0);
  const double a2 = r.a_m * r.a_m;
  EXPECT_NEAR(r.stress.shear_stress_Pa(), r.f_t_expected_N / a2, 1e-6 * r.f_t_expected_N / a2);
}

// A reduced cell (4 D wide, 4 D high, coarse sand only, high rates, short windows): not a
// measurement, but its readings must obey the cell's balances.
const char* kReducedRheometer = R"(name: reduced_rheometer
seed: 5
mix: {sand_5_10_kg_per_m3: 300, gravel_10_20_kg_per_m3: 0, activator_kg_per_m3: 5.85, fibres_kg_per_m3: 60}
gradation:
  fractions:
    - {name: coarse_sand, d_min_mm: 5, d_max_mm: 10, mix_component: sand_5_10}
  paste_layer_mm: 3.0
contact:
  paste_yield_stress_Pa: 15
  plastic_viscosity_Pa_s: 120
  ball_ball: {kelvin: {k_n_N_per_m: 1.0e4, c_n_N_s_per_m: 5.0}}
formwork: {size_mm: [150, 150, 150]}
inlet: {centre_mm: [75, 75], height_mm: 300, radius_mm: 25, flow_rate_l_per_s: 1}
time: {max_time_s: 10}
)";

io::Scenario reduced_scenario() {
  io::Scenario s = io::parse_scenario(kReducedRheometer, "reduced_rheometer.yaml");
  io::RheometerSection r;
  r.normal_stresses_Pa = {1000.0};
  r.shear_rates_1_per_s = {16.0, 8.0, 4.0};
  r.strain_per_point = 2.0;
  r.transient_strain = 0.5;
  r.cell_width_diameters = 4;  // below the scenario's 10: the library's reduced cell
  r.cell_height_diameters = 4;
  r.sample_strain = 0.01;
  s.rheometer = r;
  return s;
}

TEST(RheometerCell, ReducedCellObeysItsBalances) {
  omp_set_num_threads(1);
  const io::Scenario s = reduced_scenario();
  RheometerOptions opt;
  if (std::getenv("SFRSCC_TEST_LOG")) opt.log = [](const std::string& line) { std::printf("%s\n", line.c_str()); };
  const RheometerResult r = run_rheometer(s, opt);
  EXPECT_TRUE(r.cell.reduced);
  ASSERT_EQ(r.points.size(), 3u);
  for (const RheometerPoint& p : r.points) {
    SCOPED_TRACE("rate " + std::to_string(p.flow.shear_rate_1_per_s));
    // The servo holds the normal stress (loosely in so small a cell at these rates), and the
    // virial reads the plate's load back.
    EXPECT_NEAR(p.plate_normal_stress_Pa, 1000.0, 300.0);
    EXPECT_NEAR(p.flow.normal_stress_Pa, p.plate_normal_stress_Pa,
                0.1 * p.plate_normal_stress_Pa + 3 * p.flow.normal_stress_se_Pa);
    // The material resists the shear, and the virial's τ is the plate's (momentum balance
    // across the cell in steady flow).
    EXPECT_GT(p.flow.shear_stress_Pa, 0.0);
    EXPECT_NEAR(p.flow.shear_stress_Pa, p.plate_shear_stress_Pa,
                0.1 * std::abs(p.plate_shear_stress_Pa) + 3 * p.flow.shear_stress_se_Pa);
    EXPECT_TRUE(std::isfinite(p.flow.slip_velocity_m_per_s));
    EXPECT_GT(p.bulk_shear_rate_1_per_s, 0.0);
    EXPECT_GT(p.solid_fraction, 0.35);
    EXPECT_LT(p.solid_fraction, 0.75);
  }
  const std::string json = rheometer_result_json(s, r);
  EXPECT_NE(json.find("\"flow_curve\": {"), std::string::npos);
}

TEST(RheometerCell, SameResultOnOneAndTwoThreads) {
  io::Scenario s = reduced_scenario();
  // One short point: two threads fork twice per step (the plate moves between steps).
  s.rheometer->shear_rates_1_per_s = {16.0};
  s.rheometer->strain_per_point = 0.5;
  s.rheometer->transient_strain = 0.1;
  s.rheometer->sample_strain = 0.01;
  omp_set_num_threads(1);
  const RheometerResult one = run_rheometer(s);
  omp_set_num_threads(2);
  const RheometerResult two = run_rheometer(s);
  omp_set_num_threads(1);
  ASSERT_EQ(one.points.size(), two.points.size());
  for (size_t i = 0; i < one.points.size(); ++i) {
    EXPECT_EQ(one.points[i].flow.shear_stress_Pa, two.points[i].flow.shear_stress_Pa);
    EXPECT_EQ(one.points[i].flow.normal_stress_Pa, two.points[i].flow.normal_stress_Pa);
    EXPECT_EQ(one.points[i].gap_m, two.points[i].gap_m);
  }
  EXPECT_EQ(one.steps, two.steps);
}

TEST(RheometerScenario, ShippedScenarioLoadsAndBadValuesAreRefused) {
  const io::Scenario s = io::load_scenario(std::string(SFRSCC_SCENARIO_DIR) + "/rheometer.yaml");
  ASSERT_TRUE(s.rheometer.has_value());
  EXPECT_GE(s.rheometer->cell_width_diameters, 10.0);
  EXPECT_GE(s.rheometer->strain_per_point, 5.0);
  EXPECT_LE(s.rheometer->shear_rates_1_per_s.back(), 0.5);
  EXPECT_GE(s.rheometer->shear_rates_1_per_s.front(), 20.0);
  std::string text;
  {
    std::ifstream in(std::string(SFRSCC_SCENARIO_DIR) + "/rheometer.yaml");
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  auto refused = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    t.replace(at, from.size(), to);
    try {
      io::parse_scenario(t, "rheometer.yaml");
    } catch (const io::ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string narrow = refused("cell_width_diameters: 10", "cell_width_diameters: 6");
  EXPECT_NE(narrow.find("rheometer.cell_width_diameters"), std::string::npos) << narrow;
  EXPECT_NE(narrow.find("6"), std::string::npos) << narrow;
  EXPECT_NE(narrow.find("10"), std::string::npos) << narrow;
  const std::string short_window = refused("strain_per_point: 5", "strain_per_point: 2");
  EXPECT_NE(short_window.find("rheometer.strain_per_point"), std::string::npos) << short_window;
  const std::string twice = refused("[100, 300, 2000]", "[100, 100, 2000]");
  EXPECT_NE(twice.find("rheometer.normal_stresses_Pa[1]"), std::string::npos) << twice;
}

int run(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(RheometerProgram, RefusesBadInputAndExistingResultsWritingNothing) {
  const std::filesystem::path dir = test_scenes::fresh_dir("rheometer", "refusals");
  const std::filesystem::path bad = dir.string() + "_bad.yaml";
  {
    std::ifstream in(std::string(SFRSCC_SCENARIO_DIR) + "/rheometer.yaml");
    std::string t(std::istreambuf_iterator<char>(in), {});
    t.replace(t.find("sample_strain: 0.02"), 19, "sample_strain: 2");
    std::ofstream(bad) << t;
  }
  const std::string exe = SFRSCC_RHEOMETER_EXE;
  EXPECT_EQ(run(exe + " --scenario " + bad.string() + " --out " + dir.string() + " 2>/dev/null"), 2);
  EXPECT_FALSE(std::filesystem::exists(dir));  // nothing written, not even the folder
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "flow_curve.csv") << "earlier run\n";
  EXPECT_EQ(run(exe + " --scenario " + std::string(SFRSCC_SCENARIO_DIR) + "/rheometer.yaml --out " + dir.string() +
                " 2>/dev/null"),
            2);
  std::ifstream kept(dir / "flow_curve.csv");
  std::string line;
  std::getline(kept, line);
  EXPECT_EQ(line, "earlier run");
  std::filesystem::remove_all(dir);
  std::filesystem::remove(bad);
}

// A table whose readbacks follow exact planes c = 5 + B, mu_p = 10 + 20 C_n over B 5..25 Pa and
// C_n 2..3 N s/m (C_s 0.5 N s/m shared), with errors of 1 Pa and 2 Pa s.
const char* const kTableHeader =
    "bond_s_N,c_s_N_s_per_m,c_n_N_s_per_m,bridge_yield_stress_Pa,cohesive_shear_cap,yield_stress_Pa,"
    "yield_stress_se_Pa,pressure_slope,plastic_viscosity_Pa_s,plastic_viscosity_se_Pa_s\n";
const std::string kPlaneTable = std::string("# test table\n") + kTableHeader +
                                "0.002,0.5,2,5,1,10,1,0.4,50,2\n0.002,0.5,2,25,1,30,1,0.4,50,2\n0.002,0.5,3,5,1,10,1,0.4,70,2\n";

TEST(ConcreteRheologyMap, InvertsAResolvedTableAndClampsNothing) {
  const ConcreteRheologyMap t = parse_concrete_rheology_map(kPlaneTable, "test.csv");
  ASSERT_TRUE(t.resolved());
  EXPECT_NEAR(t.a0, 5.0, 1e-9);
  EXPECT_NEAR(t.a1, 1.0, 1e-9);
  EXPECT_NEAR(t.b0, 10.0, 1e-9);
  EXPECT_NEAR(t.b2, 20.0, 1e-9);
  const ConcreteRheologyMap::Parameters q = t.invert(20.0, 60.0);
  EXPECT_NEAR(q.bridge_yield_stress_Pa, 15.0, 1e-9);
  EXPECT_NEAR(q.c_n_N_s_per_m, 2.5, 1e-12);
  // A second pair: each control follows its own readback.
  const ConcreteRheologyMap::Parameters other = t.invert(28.0, 55.0);
  EXPECT_NEAR(other.bridge_yield_stress_Pa, 23.0, 1e-9);
  EXPECT_NEAR(other.c_n_N_s_per_m, 2.25, 1e-12);
  auto message = [&](const ConcreteRheologyMap& m, double tau0, double mu) {
    try {
      m.invert(tau0, mu);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string high = message(t, 31.0, 60.0);
  EXPECT_NE(high.find("contact.concrete_yield_stress_Pa = 31 Pa: outside the calibration table's range [10, 30] Pa"),
            std::string::npos)
      << high;
  const std::string low_mu = message(t, 20.0, 45.0);
  EXPECT_NE(low_mu.find("contact.concrete_plastic_viscosity_Pa_s = 45 Pa s"), std::string::npos) << low_mu;
  // Inside both readback ranges but outside the rows' controls: refused with the numbers, neither
  // clamped to the edge nor extrapolated. mu_p = -10 + 4 B + 20 C_n: at B 25 Pa, 60 Pa s needs C_n
  // -1.5 N s/m; and (10, 80) needs C_n 3.5 N s/m above the rows' 3.
  const ConcreteRheologyMap tilted = parse_concrete_rheology_map(
      std::string(kTableHeader) +
          "0.002,0.5,2,5,1,10,1,0.4,50,2\n0.002,0.5,2,25,1,30,1,0.4,130,2\n0.002,0.5,3,5,1,10,1,0.4,70,2\n",
      "tilted.csv");
  const std::string clamp = message(tilted, 30.0, 60.0);
  EXPECT_NE(clamp.find("c_n_N_s_per_m = -1.5 N s/m; the table's rows cover [5, 25] Pa and [2, 3] N s/m"), std::string::npos)
      << clamp;
  const std::string beyond = message(tilted, 10.0, 80.0);
  EXPECT_NE(beyond.find("c_n_N_s_per_m = 3.5"), std::string::npos) << beyond;
  // Too few rows, rows on a line, rows that disagree on the shared laws, a control at zero:
  // refused with the line.
  const std::string two_rows = kPlaneTable.substr(0, kPlaneTable.rfind("0.002,0.5,3"));
  EXPECT_NO_THROW(parse_concrete_rheology_map(two_rows + "0.002,0.5,3,5,1,10,1,0.4,70,2\n", "t.csv"));
  EXPECT_THROW(parse_concrete_rheology_map(two_rows, "t.csv"), std::invalid_argument);
  EXPECT_THROW(parse_concrete_rheology_map(two_rows + "0.002,0.5,2,15,1,20,1,0.4,50,2\n", "t.csv"), std::invalid_argument);
  EXPECT_THROW(parse_concrete_rheology_map(two_rows + "0.003,0.5,3,5,1,10,1,0.4,70,2\n", "t.csv"), std::invalid_argument);
  EXPECT_THROW(parse_concrete_rheology_map(two_rows + "0.002,0.7,3,5,1,10,1,0.4,70,2\n", "t.csv"), std::invalid_argument);
  EXPECT_THROW(parse_concrete_rheology_map(two_rows + "0.002,0.5,0,5,1,10,1,0.4,70,2\n", "t.csv"), std::invalid_argument);
  // Readbacks that move less than twice their errors over the rows: unresolved, every value refused.
  const ConcreteRheologyMap noisy = parse_concrete_rheology_map(
      std::string(kTableHeader) +
          "0.002,0.5,2,5,1,40,12,0.3,55,12\n0.002,0.5,2,25,1,44,12,0.3,58,12\n0.002,0.5,3,5,1,38,12,0.3,60,12\n",
      "noisy.csv");
  EXPECT_FALSE(noisy.resolved());
  EXPECT_NE(message(noisy, 40.0, 57.0).find("does not resolve"), std::string::npos);
}

// The committed table: it parses, its planes pass through its rows within their errors, and it
// either inverts (resolved) or refuses every stated value with the reason.
TEST(ConcreteRheologyMap, CommittedTable) {
  const ConcreteRheologyMap& m = concrete_rheology_map();
  ASSERT_GE(m.rows.size(), 3u);
  for (const auto& r : m.rows) {
    EXPECT_NEAR(m.yield_stress_Pa(r.bridge_yield_stress_Pa, r.c_n_N_s_per_m), r.yield_stress_Pa, 3 * r.yield_stress_se_Pa);
    EXPECT_NEAR(m.plastic_viscosity_Pa_s(r.bridge_yield_stress_Pa, r.c_n_N_s_per_m), r.plastic_viscosity_Pa_s,
                3 * r.plastic_viscosity_se_Pa_s);
  }
  const double tau0 = 0.5 * (m.yield_stress_min_Pa + m.yield_stress_max_Pa);
  const double mu = 0.5 * (m.plastic_viscosity_min_Pa_s + m.plastic_viscosity_max_Pa_s);
  if (m.resolved()) {
    const ConcreteRheologyMap::Parameters q = m.invert(tau0, mu);
    EXPECT_NEAR(m.yield_stress_Pa(q.bridge_yield_stress_Pa, q.c_n_N_s_per_m), tau0, 1e-9 * tau0);
  } else {
    try {
      m.invert(tau0, mu);
      ADD_FAILURE() << "an unresolved table inverted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("contact.concrete_yield_stress_Pa"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("does not resolve"), std::string::npos) << e.what();
    }
  }
}

// The scenario's concrete keys: both or neither, not with the paste's; through the map to the laws.
TEST(ConcreteRheologyMap, ScenarioKeysAreCheckedAndSetTheLaws) {
  std::string text;
  {
    std::ifstream in(std::string(SFRSCC_SCENARIO_DIR) + "/rheometer.yaml");
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  const size_t at = text.find("  paste_yield_stress_Pa:");
  ASSERT_NE(at, std::string::npos);
  const size_t end = text.find("  ball_ball:", at);
  std::string stated = text;
  stated.replace(at, end - at, "  concrete_yield_stress_Pa: 20\n  concrete_plastic_viscosity_Pa_s: 60\n");
  const io::Scenario s = io::parse_scenario(stated, "stated.yaml");
  ASSERT_TRUE(s.contact.concrete_yield_stress_Pa.has_value());
  core::SfrsccContactParams p = s.contact;
  apply_concrete_rheology(parse_concrete_rheology_map(kPlaneTable, "test.csv"), 20.0, 60.0, p);
  EXPECT_NEAR(p.ball_ball.bridge_yield_stress_Pa, 15.0, 1e-9);
  EXPECT_NEAR(p.ball_ball.kelvin.c_n_N_s_per_m, 2.5, 1e-12);  // the map's, in place of the scenario's 5
  EXPECT_EQ(p.ball_wall.c_n_N_s_per_m, s.contact.ball_wall.c_n_N_s_per_m);
  EXPECT_EQ(p.tangential_ball_ball.c_s_N_s_per_m, 0.5);
  EXPECT_EQ(p.tangential_ball_wall.c_s_N_s_per_m, 0.5);
  EXPECT_EQ(p.tangential_ball_ball.bond_s_N, 0.002);
  EXPECT_TRUE(p.cohesive_shear_cap);
  // The engine's configuration goes through the committed map: set (and the stable time step
  // follows the map's C_n), or refused with the key.
  core::Rng rng(1);
  const core::ElementSet set = core::generate_elements(element_gradation_from(s), 1e-3, 2.0, rng);
  if (concrete_rheology_map().resolved()) {
    const ConcreteRheologyMap& m = concrete_rheology_map();
    const double tau0 = 0.5 * (m.yield_stress_min_Pa + m.yield_stress_max_Pa);
    const double mu = 0.5 * (m.plastic_viscosity_min_Pa_s + m.plastic_viscosity_max_Pa_s);
    io::Scenario inside = s;
    inside.contact.concrete_yield_stress_Pa = tau0;
    inside.contact.concrete_plastic_viscosity_Pa_s = mu;
    try {
      const ConcreteRheologyMap::Parameters q = m.invert(tau0, mu);
      const core::WorldConfig cfg = world_config_from(inside, set, 1e-3);
      EXPECT_EQ(cfg.sfrscc.ball_ball.kelvin.c_n_N_s_per_m, q.c_n_N_s_per_m);
      EXPECT_EQ(cfg.sfrscc.ball_ball.bridge_yield_stress_Pa, q.bridge_yield_stress_Pa);
      core::WorldConfig stiffer = cfg;
      stiffer.sfrscc.ball_ball.kelvin.c_n_N_s_per_m = 4 * q.c_n_N_s_per_m;
      const core::BodyMasses bodies = core::body_masses(cfg, set.mass_kg, nullptr);
      EXPECT_LT(core::stable_time_step_s(stiffer, bodies), core::stable_time_step_s(cfg, bodies));
    } catch (const std::invalid_argument& e) {
      // The middle of both ranges may need a control outside the rows: then refused with it.
      EXPECT_NE(std::string(e.what()).find("the table's rows cover"), std::string::npos) << e.what();
    }
  } else {
    EXPECT_THROW(world_config_from(s, set, 1e-3), std::invalid_argument);
  }
  // One of the pair alone, or with the paste's inputs: refused by the loader.
  std::string alone = text;
  alone.replace(at, end - at, "  concrete_yield_stress_Pa: 20\n");
  EXPECT_THROW(io::parse_scenario(alone, "alone.yaml"), io::ScenarioError);
  EXPECT_THROW(io::parse_scenario(text.substr(0, at) + "  concrete_yield_stress_Pa: 20\n  concrete_plastic_viscosity_Pa_s: 80\n" +
                                      text.substr(at),
                                  "both.yaml"),
               io::ScenarioError);
}

}  // namespace
}  // namespace sfrscc::sim
