// sfrscc_bench: throughput of the DEM engine on fixed cases (a program, not a test).
//
//   sfrscc_bench --case NAME[,NAME...] [--threads N] [--steps N] [--data-dir DIR] [--csv]
//                [--sample-every N] [--thermo N] [--skin MM] [--skin-max MM] [--broad-phase-margin K]
//                [--dump FILE] [--phases]
// (`sfrscc_bench --help` explains each option and the exit codes.)
//
// Cases (see tests/bench/README.md):
//   b1a, b1b   benchmark B1 (plain granular settling, linear spring-dashpot + Coulomb)
//   b2         benchmark B2 (500 rigid straight fibres of 131 spheres + 300 spheres)
//   settling   the engine's own SFRSCC laws: C1-mix elements falling into the open mould
//   c1fibres   the C1 dosage: those elements plus 973 hooked 4D fibres
//   c3cast     the shipped C3 cube cast (packed batch) from a committed state just after landing
//   all        every case above, in that order
//
// Only the stepping loop is timed (setup, reading files and diagnostics are not), as LIGGGHTS'
// "Loop time of". The first step of the loop includes the first Verlet-list build, as it would
// in any cast; that single build is a negligible share of 20,000 steps.
#include <omp.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/cli.h"
#include "core/fibre_geometry.h"
#include "core/mix.h"
#include "core/placement.h"
#include "core/world.h"
#ifdef SFRSCC_BENCH_C3_SCENARIO
#include "io/scenario.h"
#include "sim/cast.h"
#endif

namespace {

using sfrscc::core::ContactModel;
using sfrscc::core::ElementGradation;
using sfrscc::core::ElementSet;
using sfrscc::core::FibreGeometry;
using sfrscc::core::FibreShape;
using sfrscc::core::kPi;
using sfrscc::core::MixDesign;
using sfrscc::core::PairClass;
using sfrscc::core::Quat;
using sfrscc::core::Rng;
using sfrscc::core::Vec3;
using sfrscc::core::World;
using sfrscc::core::WorldConfig;

#ifndef SFRSCC_BENCH_DATA_DIR
#define SFRSCC_BENCH_DATA_DIR "tests/bench/data"
#endif

// Common to B1 and B2 (B1.md): box [0, 0.15 m]^3, density 2400 kg/m^3, k_n = 1e4 N/m,
// k_t = 2/7 k_n, mu = 0.5.
constexpr double kBox_m = 0.15;
constexpr double kBenchDensity_kg_per_m3 = 2400.0;
constexpr double kBenchKn_N_per_m = 1.0e4;
constexpr double kBenchMu = 0.5;
// The C1 mould and the column the fresh concrete is dropped from (three mould heights).
constexpr double kMould_m = 0.15;
constexpr double kColumnHeight_m = 0.45;

struct Options {
  std::vector<std::string> cases;
  int threads = 0;          // 0: OMP_NUM_THREADS / the OpenMP default
  long steps = -1;          // -1: the case's own number of steps
  std::string data_dir = SFRSCC_BENCH_DATA_DIR;
  bool csv = false;
  long sample_every = 1;    // stats().contacts is a copy of a counter: sampling every step is free
  long thermo_every = 0;    // > 0: print KE / contacts / mean height every N steps (untimed)
  // Verlet skin: the case's own fixed skin unless given (WorldConfig::skin_m / skin_max_m:
  // skin_max_mm > skin_mm gives per-body skins from each body's speed).
  double skin_mm = -1, skin_max_mm = -1;
  double margin_skins = -1;  // WorldConfig::broad_phase_margin_skins unless given
  // Final state of every body, %.17g (exact round trip), to compare two builds bit for bit;
  // with several cases, FILE gets the case name appended (FILE.b1a, ...).
  std::string dump_path;
  // Wall-clock breakdown of the stepping by phase and thread, and of the rebuilds by part
  // (World::set_phase_timing), printed after each case's line (on stderr with --csv).
  bool phases = false;
  // Run the shipped C3 cast to write_at_s and write the bodies' state for --case c3cast.
  std::string write_c3cast_path;
  double write_at_s = 0.25;
  // B1's spheres loaded in ascending order of this coordinate (0 x, 1 y, 2 z) instead of the
  // position file's: how much the second thread gains from the memory order of the input
  // (docs/benchmarks.md §6). -1: the file's order.
  int sort_b1_axis = -1;
};

// The skin options applied to a case's configuration (before its world is made).
void apply_skin(const Options& o, WorldConfig& cfg) {
  if (o.skin_mm > 0) cfg.skin_m = 1e-3 * o.skin_mm;
  if (o.skin_max_mm > 0) cfg.skin_max_m = 1e-3 * o.skin_max_mm;
  if (o.margin_skins >= 0) cfg.broad_phase_margin_skins = o.margin_skins;
}
std::string skin_note(const WorldConfig& cfg) {
  std::ostringstream s;
  s << "skin=" << cfg.skin_m << " m";
  if (cfg.skin_max_m > cfg.skin_m) s << " per body up to " << cfg.skin_max_m << " m";
  return s.str();
}

// A case ready to step: the world, how long to run, and what to measure.
struct Case {
  std::string name;
  std::unique_ptr<World> world;
  long steps = 0;
  // Mass of one fibre member sphere for the LIGGGHTS-convention kinetic energy (B2: 131 equal
  // point masses; the product's fibres: total mass / members).
  double member_mass_kg = 0;
  std::string note;  // one line on the setup (dt, counts), printed in the human-readable output
};

struct Result {
  std::string name;
  int threads = 0;
  long steps = 0;
  size_t spheres = 0;          // elements + fibre member spheres
  size_t elements = 0, fibres = 0;
  double dt_s = 0;
  double wall_s = 0;           // the stepping loop only
  double cpu_s = 0;            // process CPU time of the loop (all threads): robust against a busy machine
  double mean_contacts = 0;    // mean of stats().contacts over the samples
  size_t rebuilds = 0;         // Verlet rebuilds during the loop
  size_t queries = 0;          // of those, with a broad-phase query
  double ke_J = 0;             // World::kinetic_energy_J (translation + rotation)
  double ke_trans_J = 0;       // sum 1/2 m v^2 over all spheres (what LIGGGHTS' thermo "ke" prints)
  double mean_z_m = 0;         // mean height of the elements (the large spheres)
  size_t final_pair_contacts = 0, final_wall_contacts = 0;
  double load1 = 0;            // 1-minute load average when the case started
  std::string wait_policy;     // OMP_WAIT_POLICY as set in the environment ("default" if unset)
  std::optional<sfrscc::core::PhaseTimes> phases;  // --phases
};

// The command line (apps/cli.h). Returns the exit code when the program is done before it starts
// (help, version, a usage error).
std::optional<int> parse(int argc, char** argv, Options& o) {
  namespace cli = sfrscc::cli;
  cli::CommandLine cl("sfrscc_bench",
                      {"--case b1a|b1b|b2|settling|c1fibres|all[,...] [OPTIONS]"},
                      "Throughput of the DEM engine on fixed cases (tests/bench/README.md); only the stepping loop is\n"
                      "timed. One line per case, or CSV rows with --csv.");
  CLI::App& app = cl.app();
  std::vector<std::string> known = {"b1a", "b1b", "b2", "settling", "c1fibres"};
#ifdef SFRSCC_BENCH_C3_SCENARIO
  known.push_back("c3cast");
#endif
  cl.add_parsed(
        "--case",
        [&o, known](const std::string& text) -> std::string {
          std::stringstream s(text);
          for (std::string c; std::getline(s, c, ',');) {
            if (c == "all") o.cases.insert(o.cases.end(), known.begin(), known.end());
            else if (std::find(known.begin(), known.end(), c) != known.end() || c == "c3cast") o.cases.push_back(c);
            else return "unknown case '" + c + "' (allowed: b1a, b1b, b2, settling, c1fibres, c3cast, all)";
          }
          return "";
        },
        "NAME[,NAME...]", "b1a, b1b (benchmark B1), b2 (B2), settling, c1fibres, c3cast, or all; comma-separated and repeatable, run in the order given")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cl.add_threads(o.threads, "OMP_NUM_THREADS or the OpenMP default");
  cl.add_integer("--steps", o.steps, cli::IntegerRange::at_least(1), "N", "steps per case (default: the case's own number)");
  app.add_option("--data-dir", o.data_dir, "the B1/B2 position files (default: " + o.data_dir + ")")->type_name("DIR");
  app.add_flag("--csv", o.csv, "CSV rows instead of the readable lines");
  cl.add_integer("--sample-every", o.sample_every, cli::IntegerRange::at_least(1), "N", "sample the contact count every N steps (default 1)");
  cl.add_integer("--thermo", o.thermo_every, cli::IntegerRange::at_least(1), "N", "print KE, contacts and mean height every N steps (untimed)");
  cl.add_number("--skin", o.skin_mm, cli::NumberRange::above(0.0, "mm"), "MM", "Verlet skin (default: the case's own)");
  cl.add_number("--skin-max", o.skin_max_mm, cli::NumberRange::above(0.0, "mm"), "MM",
                "per-body skins from each body's speed, up to this (above --skin)");
  cl.add_number("--broad-phase-margin", o.margin_skins, cli::NumberRange::at_least(0.0), "K",
                "broad-phase margin in skins (WorldConfig::broad_phase_margin_skins)");
  app.add_option("--dump", o.dump_path, "write the final state of every body (%.17g) to FILE, for bit-identity checks")
      ->type_name("FILE");
  app.add_flag("--phases", o.phases,
               "wall-clock breakdown of the stepping by phase and thread, and of the rebuilds by part (on a shared "
               "machine only the ratios within one run mean anything)");
  app.add_option("--write-c3cast-state", o.write_c3cast_path,
                 "run the shipped C3 cast to --at-s and write the state that --case c3cast starts from (data/c3cast.state)")
      ->type_name("FILE");
  cl.add_parsed(
        "--sort-b1",
        [&o](const std::string& text) -> std::string {
          if (text.size() != 1 || text[0] < 'x' || text[0] > 'z') return "'" + text + "' (allowed: x, y, z)";
          o.sort_b1_axis = text[0] - 'x';
          return "";
        },
        "AXIS", "load B1's spheres in ascending AXIS coordinate (x, y or z) instead of the file's order");
  cl.add_number("--at-s", o.write_at_s, cli::NumberRange::above(0.0, "s"), "S", "cast time of --write-c3cast-state (default 0.25)");
  const auto done = cl.parse(argc, argv);
  if (!done && o.cases.empty() && o.write_c3cast_path.empty()) {
    std::fprintf(stderr, "sfrscc_bench: --case is required\n");
    return 2;
  }
  return done;
}

// Rows of `columns` numbers from a benchmark position file ('#' lines are comments).
std::vector<std::vector<double>> read_rows(const std::string& path, size_t columns, size_t expected_rows) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open (set --data-dir)");
  std::vector<std::vector<double>> rows;
  std::string line;
  for (size_t lineno = 1; std::getline(in, line); ++lineno) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    std::vector<double> row(columns);
    for (auto& v : row)
      if (!(s >> v)) throw std::runtime_error(path + ":" + std::to_string(lineno) + ": expected " +
                                              std::to_string(columns) + " numbers");
    rows.push_back(row);
  }
  if (rows.size() != expected_rows)
    throw std::runtime_error(path + ": " + std::to_string(rows.size()) + " rows, the benchmark has " +
                             std::to_string(expected_rows));
  return rows;
}

double sphere_mass_kg(double diameter_m, double density_kg_per_m3) {
  return density_kg_per_m3 * kPi / 6.0 * diameter_m * diameter_m * diameter_m;
}

WorldConfig bench_hooke_config(double skin_m) {
  WorldConfig cfg;
  cfg.model = ContactModel::kLinearHooke;
  cfg.hooke.k_n_N_per_m = kBenchKn_N_per_m;
  cfg.hooke.k_t_N_per_m = 2.0 / 7.0 * kBenchKn_N_per_m;
  cfg.hooke.mu = kBenchMu;
  cfg.skin_m = skin_m;
  return cfg;
}

// Applies the benchmark's dt, or stops with the engine's reason (the limit it computed).
void set_bench_time_step(World& w, double dt_s, const std::string& name) {
  try {
    w.set_time_step(dt_s);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(name + ": the engine refuses the benchmark's time step: " + e.what());
  }
}

// B1 (B1.md): spheres from the position file, six walls, linear spring-dashpot + Coulomb.
Case make_b1(const Options& o, bool big) {
  const std::string name = big ? "b1b" : "b1a";
  const double d_m = big ? 4.5e-3 : 10e-3;
  const double dt_s = big ? 1.5e-5 : 5.0e-5;
  const double skin_m = big ? 0.45e-3 : 1.0e-3;  // as the LIGGGHTS inputs (README there)
  // c_n = 2 zeta sqrt(m* k_n) for restitution 0.5, m* = m/2 (pair) and m (wall): the exact
  // values passed to LIGGGHTS (-var cnpp / cnpw), so both codes see the same numbers.
  const double c_pp = big ? 0.3260564397073899 : 1.0801249832404232;
  const double c_pw = big ? 0.4611134391332761 : 1.5275274003566182;
  WorldConfig cfg = bench_hooke_config(skin_m);
  const double c[5] = {c_pp, 0.0, 0.0, c_pw, 0.0};  // ball-ball, ball-clump, clump-clump, ball-wall, clump-wall
  std::copy(c, c + 5, cfg.hooke.c_n_N_s_per_m);
  Case k;
  k.name = name;
  apply_skin(o, cfg);
  k.world = std::make_unique<World>(cfg);
  World& w = *k.world;
  w.set_walls(sfrscc::core::closed_box_walls(Vec3::Constant(kBox_m)));
  auto rows = read_rows(o.data_dir + "/" + name + ".txt", 3, big ? 20000 : 2000);
  if (o.sort_b1_axis >= 0) {
    const size_t a = size_t(o.sort_b1_axis);
    std::stable_sort(rows.begin(), rows.end(), [a](const auto& p, const auto& q) { return p[a] < q[a]; });
  }
  const double m_kg = sphere_mass_kg(d_m, kBenchDensity_kg_per_m3);
  for (const auto& r : rows) w.add_element(Vec3(r[0], r[1], r[2]), 0.5 * d_m, 0.5 * d_m, m_kg);
  set_bench_time_step(w, dt_s, name);
  k.steps = 20000;
  std::ostringstream note;
  note << rows.size() << " spheres d=" << d_m << " m, dt=" << dt_s << " s (engine limit " << w.stable_time_step_s()
       << " s), " << skin_note(k.world->config());
  k.note = note.str();
  return k;
}

// B2 (B2.md): 500 straight fibres of 131 spheres (benchmark mass convention) + 300 spheres.
Case make_b2(const Options& o) {
  constexpr int kMembers = 131;
  constexpr double kFibreLength_m = 0.060, kMemberDiameter_m = 0.75e-3, kSphereDiameter_m = 10e-3;
  WorldConfig cfg = bench_hooke_config(0.75e-3);
  // Normal damping per pair class, exactly the values of B2.md / in.b2 (gamman_abs):
  // sphere-sphere, fibre-sphere, fibre-fibre, sphere-wall, fibre-wall (PairClass order).
  const double c[5] = {1.08012498324, 0.41118210288, 0.253922715765, 1.52752740036, 0.462781616433};
  std::copy(c, c + 5, cfg.hooke.c_n_N_s_per_m);
  // The engine's default limit, 0.3 x the critical step of the stiffest contact, is 8.25e-6 s
  // here, below B2's 1e-5 s: a fibre-tip pair (clump-clump, k_n = 1e4 N/m, c_n = 0.254 N s/m)
  // sees m_eff = 1.08e-5 kg through the tiny axial inertia of the benchmark's clump, critical
  // step 2.75e-5 s. 1e-5 s is 0.36 of it (stable, and what every code runs): admit it with 0.4.
  cfg.dt_safety = 0.4;
  // B2.md gives the clump its axial inertia (3.9065e-12 kg m^2) and LIGGGHTS integrates the
  // spin: resolve it (the engine's default for casts freezes it).
  cfg.resolve_fibre_spin = true;

  // The engine's straight fibre puts member k at -(L/2 - r) + k (L - 2r)/(n - 1) along body x,
  // i.e. (k - 65) s with s = (0.060 - 0.00075)/130: the benchmark's member positions.
  FibreShape shape;
  shape.kind = FibreShape::Kind::kStraight;
  shape.length_m = kFibreLength_m;
  shape.diameter_m = kMemberDiameter_m;
  shape.sphere_count = kMembers;
  FibreGeometry g = FibreGeometry::build(shape);
  const double s_m = (kFibreLength_m - kMemberDiameter_m) / (kMembers - 1);
  for (int kk = 0; kk < kMembers; ++kk) {
    const Vec3 expected((kk - (kMembers - 1) / 2) * s_m, 0, 0);
    if ((g.member_m[kk] - expected).norm() > 1e-12)
      throw std::logic_error("b2: engine straight-fibre member " + std::to_string(kk) + " is not at (k-65)s");
  }
  // Benchmark convention: the clump is 131 spheres of density 2400 (not steel wire); inertia of
  // those spheres about the centre (each 2/5 m r^2 plus m x_k^2 transverse).
  const double r_m = 0.5 * kMemberDiameter_m;
  const double m_member_kg = sphere_mass_kg(kMemberDiameter_m, kBenchDensity_kg_per_m3);
  double sum_x2_m2 = 0;
  for (const auto& x : g.member_m) sum_x2_m2 += x.squaredNorm();
  const double i_own_kg_m2 = 0.4 * m_member_kg * r_m * r_m;
  g.mass_kg = kMembers * m_member_kg;
  g.principal_inertia_kg_m2 = Vec3(kMembers * i_own_kg_m2, kMembers * i_own_kg_m2 + m_member_kg * sum_x2_m2,
                                   kMembers * i_own_kg_m2 + m_member_kg * sum_x2_m2);
  g.update_effective_mass();
  // B2.md quotes 6.9449e-5 kg, 3.9065e-12 and 2.0634e-8 kg m^2: refuse to run anything else.
  auto near = [](double a, double b) { return std::abs(a - b) <= 1e-4 * std::abs(b); };
  if (!near(g.mass_kg, 6.9449e-5) || !near(g.principal_inertia_kg_m2.x(), 3.9065e-12) ||
      !near(g.principal_inertia_kg_m2.y(), 2.0634e-8))
    throw std::logic_error("b2: fibre mass/inertia differ from B2.md");

  Case k;
  k.name = "b2";
  apply_skin(o, cfg);
  k.world = std::make_unique<World>(cfg);
  World& w = *k.world;
  w.set_walls(sfrscc::core::closed_box_walls(Vec3::Constant(kBox_m)));
  w.set_fibre_geometry(g);
  const double m_sphere_kg = sphere_mass_kg(kSphereDiameter_m, kBenchDensity_kg_per_m3);
  for (const auto& r : read_rows(o.data_dir + "/b2_spheres.txt", 3, 300))
    w.add_element(Vec3(r[0], r[1], r[2]), 0.5 * kSphereDiameter_m, 0.5 * kSphereDiameter_m, m_sphere_kg);
  for (const auto& r : read_rows(o.data_dir + "/b2_fibres.txt", 6, 500)) {
    // Body x (the shaft) onto the file's axis u.
    const Vec3 u = Vec3(r[3], r[4], r[5]).normalized();
    w.add_fibre(Vec3(r[0], r[1], r[2]), Quat::FromTwoVectors(Vec3::UnitX(), u));
  }
  set_bench_time_step(w, 1.0e-5, "b2");
  k.steps = 20000;
  k.member_mass_kg = m_member_kg;
  std::ostringstream note;
  note << "300 spheres + 500 fibres x 131, dt=1e-05 s (engine limit " << w.stable_time_step_s()
       << " s with dt_safety " << cfg.dt_safety << "), " << skin_note(cfg) << ", fibre m_eff_min=" << g.min_effective_mass_kg << " kg";
  k.note = note.str();
  return k;
}

// The C1 elements (Table 1, delta_p = 3 mm) for the 150 mm cube, placed at random in the
// column [0, 0.15]^2 x [0, 0.45] above and in the open mould. Returns the set and the centres.
struct PlacedElements {
  ElementSet set;
  std::vector<Vec3> centre_m;
};

PlacedElements place_c1_elements(const MixDesign& mix, Rng& rng) {
  const ElementGradation g = ElementGradation::from_mix(mix, 3e-3);
  const double volume_m3 = kMould_m * kMould_m * kMould_m;
  PlacedElements p;
  p.set = sfrscc::core::generate_elements(g, volume_m3, mix.non_fibre_kg_per_m3() * volume_m3, rng);
  p.centre_m = sfrscc::core::place_spheres(p.set.outer_radius_m, Vec3::Zero(), Vec3(kMould_m, kMould_m, kColumnHeight_m), rng);
  return p;
}

// settling / c1fibres: the engine's SFRSCC laws (ContactModel::kSfrscc defaults) in the open mould.
Case make_sfrscc(const Options& o, bool with_fibres) {
  const MixDesign mix;  // C1
  Rng rng(1);
  const PlacedElements el = place_c1_elements(mix, rng);
  WorldConfig cfg;  // kSfrscc, default parameters, skin and chunking
  Case k;
  k.name = with_fibres ? "c1fibres" : "settling";
  apply_skin(o, cfg);
  k.world = std::make_unique<World>(cfg);
  World& w = *k.world;
  w.set_walls(sfrscc::core::open_box_walls(Vec3::Constant(kMould_m)));
  for (size_t i = 0; i < el.set.size(); ++i)
    w.add_element(el.centre_m[i], el.set.core_radius_m[i], el.set.outer_radius_m[i], el.set.mass_kg[i]);
  std::ostringstream note;
  note << el.set.size() << " elements";
  if (with_fibres) {
    const FibreGeometry g = FibreGeometry::build(FibreShape{});  // hooked 4D, steel
    const int count = sfrscc::core::fibre_count_for_dosage(mix.fibres_kg_per_m3, kMould_m * kMould_m * kMould_m, g);
    // In the same column, clear of the aggregate cores (paste layers may be entered: the
    // fibre contacts start stress-free).
    const auto poses = sfrscc::core::place_fibres(count, g, Vec3::Zero(), Vec3(kMould_m, kMould_m, kColumnHeight_m), rng,
                                                  el.centre_m, el.set.core_radius_m);
    w.set_fibre_geometry(g);
    for (const auto& p : poses) w.add_fibre(p.position_m, p.orientation);
    k.member_mass_kg = g.mass_kg / g.members();
    note << " + " << count << " fibres x " << g.members();
  }
  w.set_time_step(w.stable_time_step_s());
  k.steps = with_fibres ? 5000 : 20000;
  note << ", dt=" << w.time_step_s() << " s (stable limit), " << skin_note(cfg);
  k.note = note.str();
  return k;
}

// c3cast: the shipped C3 scenario (launch_free_scripts/scenarios/c3.yaml, feed packed_batch) from
// the bodies' state of data/c3cast.state, written by --write-c3cast-state at t = 0.25 s, just
// after the batch landed (the list of the old skins peaked at landing, t = 0.175 s), while
// it compacts: about 1,300 elements and 1,946 fibres of 131 spheres, the most contacts of the cast.
// The world is the cast's own (configuration, walls, fibre geometry and time step from
// sim::Cast); the contact histories are not stored (they would take 6 MB): the shear springs
// start unloaded, which changes the first steps' forces, not the work per step.
// File: a text line "sfrscc-bench-state 1", then little-endian uint64 element and fibre counts,
// int64 step, double time; per element 12 doubles (x, v, omega, core and outer radius, mass),
// per fibre 13 (X, V, q w x y z, L).
constexpr char kStateMagic[] = "sfrscc-bench-state 1\n";

#ifdef SFRSCC_BENCH_C3_SCENARIO
struct C3Source {
  sfrscc::io::Scenario scenario;
  std::string yaml;
};
C3Source c3_scenario() {
  const std::string path = SFRSCC_BENCH_C3_SCENARIO;
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the C3 scenario");
  std::stringstream text;
  text << in.rdbuf();
  return {sfrscc::io::parse_scenario(text.str(), path), text.str()};
}

int write_c3cast_state(const Options& o) {
  const C3Source src = c3_scenario();
  sfrscc::sim::Cast cast(src.scenario, src.yaml);
  double next_print_s = 0;
  while (cast.progress().time_s < o.write_at_s && !cast.done()) {
    cast.advance(100);
    const auto p = cast.progress();
    if (p.time_s >= next_print_s) {
      std::fprintf(stderr, "  t %.4f s  step %lld  pairs %zu  contacts %zu  rebuilds %zu  KE %.4e J\n", p.time_s,
                   static_cast<long long>(p.step), p.pairs, p.contacts, p.rebuilds, p.kinetic_energy_J);
      next_print_s += 0.025;
    }
  }
  const World& w = cast.world();
  std::FILE* out = std::fopen(o.write_c3cast_path.c_str(), "wb");
  if (!out) throw std::runtime_error(o.write_c3cast_path + ": cannot write");
  const auto& E = w.elements();
  const auto& F = w.fibres();
  const uint64_t counts[2] = {E.size(), F.size()};
  const int64_t step = w.step_count();
  const double time_s = w.time_s();
  std::fwrite(kStateMagic, 1, sizeof(kStateMagic) - 1, out);
  std::fwrite(counts, sizeof(counts), 1, out);
  std::fwrite(&step, sizeof(step), 1, out);
  std::fwrite(&time_s, sizeof(time_s), 1, out);
  auto put = [&](const double* v, size_t n) { std::fwrite(v, sizeof(double), n, out); };
  for (size_t e = 0; e < E.size(); ++e) {
    put(E.position_m[e].data(), 3);
    put(E.velocity_m_per_s[e].data(), 3);
    put(E.angular_velocity_rad_per_s[e].data(), 3);
    const double radii_mass[3] = {E.core_radius_m[e], E.outer_radius_m[e], E.mass_kg[e]};
    put(radii_mass, 3);
  }
  for (size_t f = 0; f < F.size(); ++f) {
    put(F.position_m[f].data(), 3);
    put(F.velocity_m_per_s[f].data(), 3);
    const Quat& q = F.orientation[f];
    const double wxyz[4] = {q.w(), q.x(), q.y(), q.z()};
    put(wxyz, 4);
    put(F.angular_momentum_N_m_s[f].data(), 3);
  }
  if (std::fclose(out) != 0) throw std::runtime_error(o.write_c3cast_path + ": write failed");
  std::printf("wrote %s: %zu elements, %zu fibres at t = %.6f s (step %lld)\n", o.write_c3cast_path.c_str(), E.size(), F.size(),
              time_s, static_cast<long long>(step));
  return 0;
}

Case make_c3cast(const Options& o) {
  const C3Source src = c3_scenario();
  const sfrscc::sim::Cast cast(src.scenario, src.yaml);  // the cast's world before its pour
  const World& ref = cast.world();
  const std::string path = o.data_dir + "/c3cast.state";
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open (set --data-dir)");
  std::string magic(sizeof(kStateMagic) - 1, '\0');
  uint64_t counts[2] = {0, 0};
  int64_t step = 0;
  double time_s = 0;
  in.read(magic.data(), long(magic.size()));
  in.read(reinterpret_cast<char*>(counts), sizeof(counts));
  in.read(reinterpret_cast<char*>(&step), sizeof(step));
  in.read(reinterpret_cast<char*>(&time_s), sizeof(time_s));
  if (!in || magic != kStateMagic || counts[0] > 100000 || counts[1] > 100000)
    throw std::runtime_error(path + ": not a bench state (write one with --write-c3cast-state)");
  std::vector<double> v(size_t(counts[0] * 12 + counts[1] * 13));
  in.read(reinterpret_cast<char*>(v.data()), long(v.size() * sizeof(double)));
  if (!in || in.peek() != std::char_traits<char>::eof())
    throw std::runtime_error(path + ": truncated or too long for " + std::to_string(counts[0]) + " elements and " +
                             std::to_string(counts[1]) + " fibres");
  WorldConfig cfg = ref.config();
  apply_skin(o, cfg);
  Case k;
  k.name = "c3cast";
  k.world = std::make_unique<World>(cfg);
  World& w = *k.world;
  w.set_walls(ref.walls());
  w.set_fibre_geometry(ref.fibre_geometry());
  const double* p = v.data();
  auto vec = [&p]() {
    const Vec3 x(p[0], p[1], p[2]);
    p += 3;
    return x;
  };
  for (uint64_t e = 0; e < counts[0]; ++e) {
    const Vec3 x = vec(), vel = vec(), omega = vec();
    const uint32_t id = w.add_element(x, p[0], p[1], p[2], vel);
    p += 3;
    w.elements().angular_velocity_rad_per_s[id] = omega;
  }
  for (uint64_t f = 0; f < counts[1]; ++f) {
    const Vec3 x = vec(), vel = vec();
    const Quat q(p[0], p[1], p[2], p[3]);
    p += 4;
    const Vec3 L = vec();
    w.add_fibre(x, q, vel, L);
  }
  w.set_time_step(cast.time_step_s());
  w.set_clock(time_s, step);
  k.steps = 2000;
  k.member_mass_kg = w.fibre_geometry().mass_kg / w.fibre_geometry().members();
  std::ostringstream note;
  note << counts[0] << " elements + " << counts[1] << " fibres x " << w.fibre_geometry().members() << " from t = " << time_s
       << " s, dt=" << w.time_step_s() << " s, " << skin_note(cfg);
  k.note = note.str();
  return k;
}
#else
int write_c3cast_state(const Options&) { throw std::runtime_error("--write-c3cast-state needs the sim layer in the build"); }
Case make_c3cast(const Options&) { throw std::runtime_error("case c3cast needs the sim layer in the build (io and sim not skipped)"); }
#endif

double process_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

double load_average_1min() {
  std::ifstream in("/proc/loadavg");
  double l = -1;
  in >> l;
  return l;
}

// Translational kinetic energy of all spheres, sum 1/2 m v^2, fibre members at
// v_k = V + omega x (x_k - X): the quantity LIGGGHTS' thermo "ke" reports.
double translational_ke_J(const World& w, double member_mass_kg) {
  double ke = 0;
  const auto& E = w.elements();
  for (size_t e = 0; e < E.size(); ++e) ke += 0.5 * E.mass_kg[e] * E.velocity_m_per_s[e].squaredNorm();
  const auto& F = w.fibres();
  const size_t M = size_t(w.fibres().size() ? w.fibre_geometry().members() : 0);
  const Vec3 inv_I = w.fibre_geometry().principal_inertia_kg_m2.cwiseInverse();
  for (size_t f = 0; f < F.size(); ++f) {
    // omega from L (world frame) and the current orientation, not the engine's cached value.
    const Vec3 body_L = F.orientation[f].conjugate() * F.angular_momentum_N_m_s[f];
    const Vec3 omega = F.orientation[f] * body_L.cwiseProduct(inv_I);
    for (size_t k = 0; k < M; ++k) {
      const Vec3 v = F.velocity_m_per_s[f] + omega.cross(F.member_position_m[f * M + k] - F.position_m[f]);
      ke += 0.5 * member_mass_kg * v.squaredNorm();
    }
  }
  return ke;
}

double mean_element_height_m(const World& w) {
  const auto& X = w.elements().position_m;
  double z = 0;
  for (const auto& x : X) z += x.z();
  return X.empty() ? 0.0 : z / double(X.size());
}

Result run(Case& k, const Options& o) {
  World& w = *k.world;
  const long steps = o.steps > 0 ? o.steps : k.steps;
  Result r;
  r.name = k.name;
  r.threads = omp_get_max_threads();
  r.steps = steps;
  r.elements = w.elements().size();
  r.fibres = w.fibres().size();
  r.spheres = r.elements + r.fibres * size_t(r.fibres ? w.fibre_geometry().members() : 0);
  r.dt_s = w.time_step_s();
  r.load1 = load_average_1min();
  // On a shared 2-core machine the OpenMP wait policy decides the 2-thread figures (spinning
  // threads steal the core a descheduled partner needs): record it with every result.
  const char* policy = std::getenv("OMP_WAIT_POLICY");
  r.wait_policy = policy && *policy ? policy : "default";
  const size_t rebuilds0 = w.stats().rebuilds, queries0 = w.stats().broad_phase_queries;
  w.set_phase_timing(o.phases);
  double contact_sum = 0;
  long samples = 0;
  using Clock = std::chrono::steady_clock;
  // One clock around the whole loop (a CPU-time read is a system call: not per step); the
  // untimed thermo diagnostics are subtracted. Reading stats() between steps is a struct copy.
  Clock::duration excluded{};
  double excluded_cpu_s = 0;
  const auto t_start = Clock::now();
  const double cpu_start_s = process_cpu_s();
  for (long done = 0; done < steps;) {
    long chunk = std::min(o.sample_every - done % o.sample_every, steps - done);
    if (o.thermo_every > 0) chunk = std::min(chunk, o.thermo_every - done % o.thermo_every);
    w.step(int(chunk));
    done += chunk;
    if (done % o.sample_every == 0 || done == steps) {
      contact_sum += double(w.stats().contacts);
      ++samples;
    }
    if (o.thermo_every > 0 && done % o.thermo_every == 0) {
      const auto t0 = Clock::now();
      const double c0 = process_cpu_s();
      std::fprintf(stderr, "  %-9s step %7ld  ke %.6e J  ke_trans %.6e J  contacts %zu  pairs %zu  mean_z %.6f m\n",
                   k.name.c_str(), done, w.kinetic_energy_J(), translational_ke_J(w, k.member_mass_kg),
                   w.stats().contacts, w.stats().pairs, mean_element_height_m(w));
      excluded_cpu_s += process_cpu_s() - c0;
      excluded += Clock::now() - t0;
    }
  }
  r.wall_s = std::chrono::duration<double>(Clock::now() - t_start - excluded).count();
  if (o.phases) r.phases = w.phase_times();
  r.cpu_s = process_cpu_s() - cpu_start_s - excluded_cpu_s;
  r.mean_contacts = samples ? contact_sum / double(samples) : 0.0;
  r.rebuilds = w.stats().rebuilds - rebuilds0;
  r.queries = w.stats().broad_phase_queries - queries0;
  r.ke_J = w.kinetic_energy_J();
  r.ke_trans_J = translational_ke_J(w, k.member_mass_kg);
  r.mean_z_m = mean_element_height_m(w);
  for (PairClass c : {PairClass::kBallBall, PairClass::kBallClump, PairClass::kClumpClump})
    r.final_pair_contacts += w.contacts_of_class(c);
  for (PairClass c : {PairClass::kBallWall, PairClass::kClumpWall}) r.final_wall_contacts += w.contacts_of_class(c);
  return r;
}

// One line per body: elements (position, velocity, angular velocity), then fibres (position,
// velocity, orientation w x y z, angular momentum), every number with %.17g: two builds that
// stepped the same bits write the same file.
void dump_state(const World& w, const std::string& path) {
  std::FILE* out = std::fopen(path.c_str(), "w");
  if (!out) throw std::runtime_error(path + ": cannot write the dump");
  auto put = [&](const Vec3& v) { std::fprintf(out, " %.17g %.17g %.17g", v.x(), v.y(), v.z()); };
  std::fprintf(out, "# step %lld time %.17g s\n", static_cast<long long>(w.step_count()), w.time_s());
  const auto& E = w.elements();
  for (size_t e = 0; e < E.size(); ++e) {
    std::fprintf(out, "e %zu", e);
    put(E.position_m[e]);
    put(E.velocity_m_per_s[e]);
    put(E.angular_velocity_rad_per_s[e]);
    std::fputc('\n', out);
  }
  const auto& F = w.fibres();
  for (size_t f = 0; f < F.size(); ++f) {
    const Quat& q = F.orientation[f];
    std::fprintf(out, "f %zu", f);
    put(F.position_m[f]);
    put(F.velocity_m_per_s[f]);
    std::fprintf(out, " %.17g %.17g %.17g %.17g", q.w(), q.x(), q.y(), q.z());
    put(F.angular_momentum_N_m_s[f]);
    std::fputc('\n', out);
  }
  if (std::fclose(out) != 0) throw std::runtime_error(path + ": write failed");
}

// --phases: each phase's seconds per thread and as a share of World::step's wall time, then the
// rebuilds' parts (on the calling thread; serial parts run on it alone). The phases of a thread
// add up to the time it spent in the stepping teams; the rest of World::step is the rebuilds
// and what lies between the teams.
void print_phases(const Result& r, std::FILE* out) {
  using sfrscc::core::kRebuildParts;
  using sfrscc::core::kStepPhases;
  using sfrscc::core::RebuildPart;
  using sfrscc::core::StepPhase;
  const sfrscc::core::PhaseTimes& t = *r.phases;
  const double step_s = t.step_s > 0 ? t.step_s : 1.0;
  std::fprintf(out, "# %s phases (threads %d): World::step %.3f s on the calling thread; %% of it per thread\n",
               r.name.c_str(), r.threads, t.step_s);
  std::fprintf(out, "#   %-15s", "phase");
  for (int th = 0; th < r.threads; ++th) std::fprintf(out, "   thread %d        ", th);
  std::fputc('\n', out);
  for (size_t p = 0; p < kStepPhases; ++p) {
    std::fprintf(out, "#   %-15s", sfrscc::core::phase_name(StepPhase(p)));
    for (int th = 0; th < r.threads && size_t(th) < t.thread_s.size(); ++th)
      std::fprintf(out, "  %8.3f s %5.1f %%", t.thread_s[size_t(th)][p], 100.0 * t.thread_s[size_t(th)][p] / step_s);
    std::fputc('\n', out);
  }
  double serial_s = 0, threaded_s = 0;
  for (size_t p = 0; p < kRebuildParts; ++p)
    (sfrscc::core::part_threaded(RebuildPart(p)) ? threaded_s : serial_s) += t.rebuild_s[p];
  std::fprintf(out, "#   rebuilds %.3f s (%.1f %%): serial parts %.3f s (%.1f %%), threaded parts %.3f s (%.1f %%)\n",
               t.rebuild_total_s, 100.0 * t.rebuild_total_s / step_s, serial_s, 100.0 * serial_s / step_s, threaded_s,
               100.0 * threaded_s / step_s);
  for (size_t p = 0; p < kRebuildParts; ++p)
    std::fprintf(out, "#     %-12s %-8s %8.3f s %5.1f %%\n", sfrscc::core::part_name(RebuildPart(p)),
                 sfrscc::core::part_threaded(RebuildPart(p)) ? "threaded" : "serial", t.rebuild_s[p],
                 100.0 * t.rebuild_s[p] / step_s);
}

void print_csv_header() {
  std::printf(
      "case,threads,steps,elements,fibres,spheres,dt_s,wall_s,cpu_s,steps_per_s,particle_steps_per_s,contact_steps_per_s,"
      "mean_contacts,rebuilds,broad_phase_queries,ke_J,ke_trans_J,mean_z_m,final_pair_contacts,final_wall_contacts,load1,wait_policy\n");
}

void print_csv(const Result& r) {
  const double sps = double(r.steps) / r.wall_s;
  std::printf("%s,%d,%ld,%zu,%zu,%zu,%.6g,%.4f,%.4f,%.2f,%.6g,%.6g,%.1f,%zu,%zu,%.9e,%.9e,%.9f,%zu,%zu,%.2f,%s\n", r.name.c_str(),
              r.threads, r.steps, r.elements, r.fibres, r.spheres, r.dt_s, r.wall_s, r.cpu_s, sps, sps * double(r.spheres),
              sps * r.mean_contacts, r.mean_contacts, r.rebuilds, r.queries, r.ke_J, r.ke_trans_J, r.mean_z_m,
              r.final_pair_contacts, r.final_wall_contacts, r.load1, r.wait_policy.c_str());
}

void print_human(const Result& r) {
  const double sps = double(r.steps) / r.wall_s;
  std::printf(
      "%-9s threads %d  steps %ld  spheres %zu  wall %.3f s (cpu %.3f s)  %.1f steps/s  %.4g particle-steps/s  %.4g contact-steps/s "
      "(mean contacts %.1f)  rebuilds %zu (%zu queries)  KE %.6e J (translational %.6e J)  mean z %.6f m  final contacts %zu pair + "
      "%zu wall  load %.2f  OMP_WAIT_POLICY %s\n",
      r.name.c_str(), r.threads, r.steps, r.spheres, r.wall_s, r.cpu_s, sps, sps * double(r.spheres),
      sps * r.mean_contacts, r.mean_contacts, r.rebuilds, r.queries, r.ke_J, r.ke_trans_J, r.mean_z_m, r.final_pair_contacts,
      r.final_wall_contacts, r.load1, r.wait_policy.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (const auto done = parse(argc, argv, o)) return *done;
  if (o.threads > 0) omp_set_num_threads(o.threads);
  if (o.csv) print_csv_header();
  try {
    if (!o.write_c3cast_path.empty()) return write_c3cast_state(o);
    for (const auto& name : o.cases) {
      Case k = name == "b1a"      ? make_b1(o, false)
               : name == "b1b"    ? make_b1(o, true)
               : name == "b2"     ? make_b2(o)
               : name == "c3cast" ? make_c3cast(o)
                                  : make_sfrscc(o, name == "c1fibres");
      if (!o.csv) std::printf("# %s: %s\n", k.name.c_str(), k.note.c_str());
      std::fflush(stdout);
      const Result r = run(k, o);
      if (!o.dump_path.empty()) dump_state(*k.world, o.cases.size() > 1 ? o.dump_path + "." + k.name : o.dump_path);
      if (o.csv) print_csv(r);
      else print_human(r);
      if (r.phases) print_phases(r, o.csv ? stderr : stdout);
      std::fflush(stdout);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sfrscc_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
