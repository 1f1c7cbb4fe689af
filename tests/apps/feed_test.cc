// inlet.feed tube (sim/feed.h): the packed column carried down through the outlet. What must
// hold of it: the mass delivered follows the inlet's schedule, the stream leaves the outlet at
// the packing's solid fraction, the fed fibres are isotropic, a moving outlet lays its stream
// along its line, and the feed is deterministic and restarts bit for bit mid-pour.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <string>
#include <vector>

#include "analysis/report.h"
#include "analysis/specimen.h"
#include "sim/cast.h"

namespace sfrscc::sim {
namespace {

// The tiny scene's 40 mm mould (tests/apps/tiny_scenario.h) with 4-5 mm cores in a 1 mm paste
// layer and 20 mm straight fibres, fed through a 36 mm tube 70 mm above its floor. The rate drops from
// 0.4 to 0.2 L/s at 0.06 s, so the schedule is followed through a change.
constexpr const char* kFeedScenario = R"(
name: feed
seed: 7
mix: {cement_kg_per_m3: 425, sand_0_5_kg_per_m3: 1325, sand_5_10_kg_per_m3: 1500, gravel_10_20_kg_per_m3: 0,
      water_kg_per_m3: 200, superplasticizer_kg_per_m3: 4.5, activator_kg_per_m3: 5.85, fibres_kg_per_m3: 60}
gradation:
  fractions:
    - {name: sand, d_min_mm: 4, d_max_mm: 5, mix_component: sand_5_10, density_kg_per_m3: 2650, distribution: mass_uniform}
  paste_layer_mm: 1.0
fibre: {shape: straight, length_mm: 20, diameter_mm: 0.75, spheres: 21, count: 300}
formwork: {size_mm: [40, 40, 40], open_top: true}
inlet: {feed: tube, centre_mm: [20, 20], height_mm: 70, radius_mm: 18, flow_rate_l_per_s: 0.4,
        schedule: [{t_s: 0.06, rate_l_per_s: 0.2}], fill_excess: 0.05}
time: {dt_s: auto, max_time_s: 0.6, settle_kinetic_energy_J: 2.0e-6, settle_hold_s: 0.02}
output: {snapshot_period_s: 0.02, images: false, grid: [2, 2, 2], xdmf: false}
)";

// The scene of the mass and solid-fraction checks: the same mould and tube with a polydisperse
// gradation (cores 2-4.5 mm, mass-uniform, in a 0.5 mm paste layer: 1,222 elements poured, the
// largest 0.1 g, 1.4 % of a tenth of the pour), so that half an element is within the 2 % at a
// tenth and the packing does not form the layers of near-monosized spheres; 50 fibres in the
// batch (16 poured: no more fit among these cores); the outlet 110 mm above the floor, clear
// of the heap the pour raises under it (at 70 mm the stream piles up to the outlet and waits in
// the column at the end of the pour: TubeFeed::release).
constexpr const char* kMassScenario = R"(
name: feed_mass
seed: 7
mix: {cement_kg_per_m3: 425, sand_0_5_kg_per_m3: 1325, sand_5_10_kg_per_m3: 1500, gravel_10_20_kg_per_m3: 0,
      water_kg_per_m3: 200, superplasticizer_kg_per_m3: 4.5, activator_kg_per_m3: 5.85, fibres_kg_per_m3: 60}
gradation:
  fractions:
    - {name: sand, d_min_mm: 2, d_max_mm: 4.5, mix_component: sand_5_10, density_kg_per_m3: 2650, distribution: mass_uniform}
  paste_layer_mm: 0.5
fibre: {shape: straight, length_mm: 20, diameter_mm: 0.75, spheres: 21, count: 50}
formwork: {size_mm: [40, 40, 40], open_top: true}
inlet: {feed: tube, centre_mm: [20, 20], height_mm: 110, radius_mm: 18, flow_rate_l_per_s: 0.4,
        schedule: [{t_s: 0.06, rate_l_per_s: 0.2}], fill_excess: 0.05}
time: {dt_s: auto, max_time_s: 0.6, settle_kinetic_energy_J: 2.0e-6, settle_hold_s: 0.02}
output: {snapshot_period_s: 0.02, images: false, grid: [2, 2, 2], xdmf: false}
)";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

double world_mass_kg(const Cast& c) {
  double m = 0;
  for (double x : c.world().elements().mass_kg) m += x;
  return m + double(c.world().fibres().size()) * c.world().fibre_geometry().mass_kg;
}

double world_solid_m3(const Cast& c) {
  double v = 0;
  for (double r : c.world().elements().outer_radius_m) v += 4.0 / 3.0 * core::kPi * r * r * r;
  return v;
}

// One pour of the scene, observed at every pour check: delivered mass and solid volume against
// the inlet's volume, and each fibre's direction as it leaves the outlet.
struct Observed {
  std::vector<double> time_s, mass_kg, solid_m3, inlet_volume_m3;
  std::vector<core::Vec3> fibre_direction_at_release;
  double bulk_density = 0, solid_fraction = 0, stop_volume_m3 = 0;
  size_t elements_to_pour = 0;
  int fibres_to_pour = 0;
  int64_t steps = 0;
};

Observed observe(const char* scenario_text) {
  Observed o;
  const io::Scenario s = io::parse_scenario(scenario_text, "feed.yaml");
  Cast cast(s, io::to_yaml(s));
  const int64_t every = cast.pour_every_steps();
  size_t fibres_seen = 0;
  while (cast.progress().phase == CastPhase::kFilling && !cast.done()) {
    cast.advance(every);
    const double t = cast.world().time_s();
    o.time_s.push_back(t);
    o.mass_kg.push_back(world_mass_kg(cast));
    o.solid_m3.push_back(world_solid_m3(cast));
    // The bodies of this check entered at the last aligned step, one step before t.
    o.inlet_volume_m3.push_back(cast.inlet().poured_volume_m3(t - every * cast.time_step_s()));
    for (; fibres_seen < cast.world().fibres().size(); ++fibres_seen)
      o.fibre_direction_at_release.push_back(cast.world().fibre_direction(uint32_t(fibres_seen)));
  }
  const TubeFeed* tube = cast.tube_feed();
  EXPECT_NE(tube, nullptr);
  o.bulk_density = tube->bulk_density_kg_per_m3();
  o.solid_fraction = tube->solid_fraction();
  const auto& size = s.formwork.size_m;
  o.stop_volume_m3 = size[0] * size[1] * size[2] * (1.0 + s.inlet.fill_excess);
  o.elements_to_pour = tube->elements_to_release();
  o.fibres_to_pour = tube->fibres_to_release();
  o.steps = cast.world().step_count();
  return o;
}

const Observed& observed_pour() {
  static const Observed o = observe(kFeedScenario);
  return o;
}

const Observed& observed_mass_pour() {
  static const Observed o = observe(kMassScenario);
  return o;
}

// The mass in the cast follows rho_bulk V(t), V the inlet's delivered volume up to the stop
// volume (through the rate change), within 2 % once a tenth of the pour is in, and the whole
// pour is the stop volume's mass. The feed meters its elements by mass (TubeFeed): this scene
// reads 1.005, 0.999, 0.999, 1.000 rho V at a tenth, a quarter, half and three quarters of the
// pour. Releasing what crosses a plane carried at Q/A (the column's own mass profile, fibres by
// their centroid) reads 1.024, 1.021, 1.023 (the column's dense lower part), then 0.923 at
// three quarters (elements waiting behind fibres sunk into their place), and 1.010 at the end.
//
// The stream's solid fraction at the outlet: the solid volume that entered over a quarter of
// the pour (by delivered volume), over the bulk volume the inlet delivered meanwhile, is the
// packing's (measured in the column's middle) within 5 %. This scene reads 1.010, 0.997, 1.000,
// 0.986; the plane carried at Q/A reads 1.023, 1.023, 0.718, 0.453.
// One test for both (one pour: each test is a process of its own, and this scene takes 30-40 s).
TEST(TubeFeed, MassAndSolidFractionFollowTheSchedule) {
#if defined(__SANITIZE_ADDRESS__)
  // 36 s in Release, 747 s under ASan+UBSan: the sanitizers see the feed's code in the other
  // TubeFeed tests, which pour the same way on a smaller scene.
  GTEST_SKIP() << "the 1,222-element pour is checked in the release build";
#endif
  const Observed& o = observed_mass_pour();
  ASSERT_GT(o.time_s.size(), 20u);
  std::printf("tube feed: %zu elements, %d fibres poured in %lld steps; bulk density %.0f kg/m3, solid fraction %.3f\n",
              o.elements_to_pour, o.fibres_to_pour, static_cast<long long>(o.steps), o.bulk_density, o.solid_fraction);
  // The ratio at a tenth, a quarter, half and three quarters of the pour, for the log.
  for (double part : {0.1, 0.25, 0.5, 0.75}) {
    size_t k = 0;
    while (k + 1 < o.time_s.size() && o.inlet_volume_m3[k] < part * o.stop_volume_m3) ++k;
    std::printf("mass / (rho V) at %.2f of the pour: %.4f\n", part, o.mass_kg[k] / (o.bulk_density * o.inlet_volume_m3[k]));
  }
  std::printf("mass at the end / (rho V_stop): %.4f\n", o.mass_kg.back() / (o.bulk_density * o.stop_volume_m3));
  int checked = 0;
  for (size_t k = 0; k + 1 < o.time_s.size(); ++k) {
    if (o.inlet_volume_m3[k] < 0.1 * o.stop_volume_m3) continue;
    // The schedule ends at the stop volume (the inlet's record does not).
    const double expected = o.bulk_density * std::min(o.inlet_volume_m3[k], o.stop_volume_m3);
    EXPECT_NEAR(o.mass_kg[k] / expected, 1.0, 0.02) << "at t = " << o.time_s[k] << " s";
    ++checked;
  }
  EXPECT_GT(checked, 10);
  EXPECT_NEAR(o.mass_kg.back() / (o.bulk_density * o.stop_volume_m3), 1.0, 0.02);

  // The solid fraction, over quarters of the delivered volume.
  const size_t n = o.time_s.size();
  EXPECT_GT(o.solid_fraction, 0.40);
  EXPECT_LT(o.solid_fraction, 0.66);
  // Quarters of the delivered volume (the pour checks in time are not: the rate halves).
  size_t a = 0;
  for (int q = 1; q <= 4; ++q) {
    size_t b = a;
    while (b + 1 < n && o.inlet_volume_m3[b] < 0.25 * q * o.stop_volume_m3) ++b;
    const double phi = (o.solid_m3[b] - o.solid_m3[a]) / (o.inlet_volume_m3[b] - o.inlet_volume_m3[a]);
    std::printf("quarter %d (checks %zu-%zu): solid fraction / the packing's %.4f\n", q, a, b, phi / o.solid_fraction);
    EXPECT_NEAR(phi / o.solid_fraction, 1.0, 0.05) << "over checks " << a << "-" << b;
    a = b;
  }
}

// Every fibre fed, at the moment it leaves the outlet: mean |p_i| = 1/2 and mean p_i^2 = 1/3
// for isotropic directions, within 4 standard errors (0.289/sqrt N and 0.298/sqrt N).
TEST(TubeFeed, FedFibresAreIsotropic) {
  const Observed& o = observed_pour();
  const auto& p = o.fibre_direction_at_release;
  ASSERT_EQ(int(p.size()), o.fibres_to_pour);
  ASSERT_GT(p.size(), 150u);
  core::Vec3 mean_abs = core::Vec3::Zero(), mean_sq = core::Vec3::Zero();
  for (const auto& d : p) {
    mean_abs += d.cwiseAbs() / double(p.size());
    mean_sq += d.cwiseProduct(d) / double(p.size());
  }
  const double n = double(p.size());
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(mean_abs[a], 0.5, 4 * 0.2887 / std::sqrt(n)) << "axis " << a;
    EXPECT_NEAR(mean_sq[a], 1.0 / 3.0, 4 * 0.2981 / std::sqrt(n)) << "axis " << a;
  }
}

void expect_same_state(const Cast& a, const Cast& b) {
  const io::RestartState ra = a.restart_state(), rb = b.restart_state();
  ASSERT_EQ(ra.f64.size(), rb.f64.size());
  for (const auto& [k, v] : ra.f64) EXPECT_TRUE(v == rb.f64.at(k)) << k << " differs";
  for (const auto& [k, v] : ra.i64) EXPECT_TRUE(v == rb.i64.at(k)) << k << " differs";
  for (const auto& [k, v] : ra.u64) EXPECT_TRUE(v == rb.u64.at(k)) << k << " differs";
}

// Mid-pour (after a third of the pour's steps), at 1 and at 2 threads: the same bits. Then the
// restart state of the 2-thread cast, restored into a fresh cast (which packs the column again)
// and continued, gives the same bits as the straight run.
TEST(TubeFeed, DeterministicAtOneAndTwoThreadsAndRestartsBitForBit) {
  const io::Scenario s = io::parse_scenario(kFeedScenario, "feed.yaml");
  const std::string yaml = io::to_yaml(s);
  const int64_t every = Cast(s, yaml).pour_every_steps();
  const int64_t mid = (observed_pour().steps / 3 / every) * every + every / 2;  // between two pour checks
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  Cast one(s, yaml);
  one.advance(mid);
  omp_set_num_threads(2);
  Cast two(s, yaml);
  two.advance(mid);
  ASSERT_EQ(one.progress().phase, CastPhase::kFilling);
  ASSERT_GT(one.world().elements().size(), 50u);
  expect_same_state(one, two);
  const io::RestartState state = two.restart_state();
  Cast resumed(s, yaml);
  resumed.restore(state);
  two.advance(3 * every);
  resumed.advance(3 * every);
  ASSERT_GT(two.world().elements().size(), one.world().elements().size());
  expect_same_state(two, resumed);
  omp_set_num_threads(threads);
}

// A line of pour: the outlet moves along x at 0.3 m/s over a 120 mm long mould. Every element
// leaves the outlet within the tube's radius of the outlet's axis at that moment, and the
// stream's entry point advances with the outlet.
// Releasing each body as soon as its centre crosses the plane fails this: a fibre released while
// the element it rests on is still held sinks into its place, and the element, released onto the
// wire, is thrown out at 20 m/s (25 mm from the outlet's axis one millisecond later).
TEST(TubeFeed, MovingInletDeliversAlongItsLine) {
  std::string text = replaced(kFeedScenario, "size_mm: [40, 40, 40]", "size_mm: [120, 40, 40]");
  text = replaced(text, "centre_mm: [20, 20]", "centre_mm: [20, 20], velocity_mm_per_s: [300, 0]");
  text = replaced(text, "fill_excess: 0.05}", "fill_excess: 0.05, pour_volume_l: 0.064}");
  const io::Scenario s = io::parse_scenario(text, "feed.yaml");
  Cast cast(s, io::to_yaml(s));
  const int64_t every = cast.pour_every_steps();
  size_t seen = 0;
  std::vector<double> mean_x;
  while (cast.progress().phase == CastPhase::kFilling && !cast.done()) {
    const double t_release = cast.world().time_s();
    cast.advance(every);
    const auto& E = cast.world().elements();
    if (E.size() == seen) continue;
    const double centre_x = cast.inlet().state_at(t_release).centre_m.x();
    double sum = 0;
    for (size_t e = seen; e < E.size(); ++e) {
      // Released at t_release and moved one pour interval since: by at most v dt + a few um.
      const double drift = 0.3 * every * cast.time_step_s() + 1e-4;
      EXPECT_LE(std::abs(E.position_m[e].x() - centre_x), 0.018 + drift) << "element " << e;
      EXPECT_LE(std::abs(E.position_m[e].y() - 0.020), 0.018 + 1e-4) << "element " << e;
      sum += E.position_m[e].x();
    }
    mean_x.push_back(sum / double(E.size() - seen));
    seen = E.size();
  }
  ASSERT_GT(mean_x.size(), 20u);
  // The pour takes ~0.2 s: the entry point moves ~60 mm along x, the line of pour.
  EXPECT_GT(mean_x.back() - mean_x.front(), 0.040);
}

// The strike-off on two casts of a 40 mm mould fed by the tube, run to rest: one filled to the
// rim (the mould's volume at the packing's own bulk density, fill_excess 0), one overfilled by
// 40 %. The analysed specimen holds exactly the fibres whose centroid lies at or below the rim,
// the struck-off count is every fibre above it, and no element centre above the rim belongs to
// the specimen; the overfilled cast leaves bodies above the rim (it has something to strike
// off) and its specimen reads the same eta as the cast filled to the rim within 4 standard
// errors of the difference of two casts (0.289 sqrt(1/N1 + 1/N2) per axis). Analysing without
// the strike-off counts the heap and fails the counts.
struct StruckCast {
  analysis::OrientationReport report;
  size_t fibres = 0, fibres_above_rim = 0, elements = 0, elements_above_rim = 0, elements_in_specimen = 0;
};

StruckCast cast_to_rest(double fill_excess) {
  // The tiny scene's large elements (5-10 mm cores, 3 mm paste): few bodies, a few seconds.
  const std::string text = R"(
name: struck
seed: 11
mix: {cement_kg_per_m3: 425, sand_0_5_kg_per_m3: 1325, sand_5_10_kg_per_m3: 150, gravel_10_20_kg_per_m3: 250,
      water_kg_per_m3: 200, superplasticizer_kg_per_m3: 4.5, activator_kg_per_m3: 5.85, fibres_kg_per_m3: 60}
gradation:
  fractions:
    - {name: sand, d_min_mm: 5, d_max_mm: 10, mix_component: sand_5_10, density_kg_per_m3: 2650, distribution: mass_uniform}
  paste_layer_mm: 3.0
fibre: {shape: straight, length_mm: 20, diameter_mm: 0.75, spheres: 11, count: 400}
formwork: {size_mm: [40, 40, 40], open_top: true}
inlet: {feed: tube, centre_mm: [20, 20], height_mm: 60, radius_mm: 18, flow_rate_l_per_s: 1.0, fill_excess: )" +
                           std::to_string(fill_excess) + R"(}
time: {dt_s: auto, max_time_s: 0.4, settle_kinetic_energy_J: 2.0e-6, settle_hold_s: 0.02}
output: {snapshot_period_s: 0.02, images: false, grid: [2, 2, 2], xdmf: false}
)";
  const io::Scenario s = io::parse_scenario(text, "struck.yaml");
  Cast cast(s, io::to_yaml(s));
  while (!cast.done()) cast.advance(1000);
  std::printf("fill_excess %.2f: at rest at %.3f s after %lld steps\n", fill_excess, cast.world().time_s(),
              static_cast<long long>(cast.world().step_count()));
  StruckCast c;
  const analysis::AnalysisOptions options = cast.analysis_options();
  const double rim_m = options.box.max_m.z();
  c.report = analysis::analyse_orientation(cast.fibre_set(), options);
  const auto& F = cast.world().fibres();
  c.fibres = F.size();
  for (size_t f = 0; f < F.size(); ++f) c.fibres_above_rim += F.position_m[f].z() > rim_m;
  const auto& E = cast.world().elements();
  c.elements = E.size();
  for (size_t e = 0; e < E.size(); ++e) c.elements_above_rim += E.position_m[e].z() > rim_m;
  for (size_t e : analysis::elements_in_specimen(E.position_m, options.box)) {
    EXPECT_LE(E.position_m[e].z(), rim_m) << "element " << e;
    ++c.elements_in_specimen;
  }
  return c;
}

TEST(TubeFeed, StrikeOffCountsOnlyTheSpecimen) {
  const StruckCast rim = cast_to_rest(0.0), over = cast_to_rest(0.4);
  std::printf("filled to the rim: %zu fibres (%zu above it), %zu elements (%zu above); overfilled 40 %%: %zu fibres (%zu "
              "above), %zu elements (%zu above)\n",
              rim.fibres, rim.fibres_above_rim, rim.elements, rim.elements_above_rim, over.fibres, over.fibres_above_rim,
              over.elements, over.elements_above_rim);
  for (const StruckCast* c : {&rim, &over}) {
    EXPECT_EQ(c->report.global.fibre_count, c->fibres - c->fibres_above_rim);
    EXPECT_EQ(c->report.fibres_struck_off, c->fibres_above_rim);
    EXPECT_EQ(c->elements_in_specimen, c->elements - c->elements_above_rim);
  }
  EXPECT_GT(over.fibres_above_rim, 0u);
  EXPECT_GT(over.elements_above_rim, 0u);
  const double n1 = double(rim.report.global.fibre_count), n2 = double(over.report.global.fibre_count);
  ASSERT_GT(n1, 100.0);
  ASSERT_GT(n2, 100.0);
  const double tolerance = 4 * 0.2887 * std::sqrt(1 / n1 + 1 / n2);
  for (int a = 0; a < 3; ++a)
    EXPECT_NEAR(over.report.global.eta(a), rim.report.global.eta(a), tolerance) << "axis " << a;
}

}  // namespace
}  // namespace sfrscc::sim
