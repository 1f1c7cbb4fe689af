// Elements poured into a mould come to rest under the laws of the paper (Fig. 5 law between
// elements, Kelvin against the formwork), with nothing lost and no deep overlap; the result is
// identical for 1 and 2 threads.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>

#include "core/mix.h"
#include "core/world.h"

namespace sfrscc::core {
namespace {

constexpr double kMould_m = 0.06;

struct Settled {
  std::vector<Vec3> position;
  double ke_J;
  double mass_kg;
  double time_s;
};

// Sand-sized elements (the 5–10 mm fraction of Table 1 at full cube dosage, in a 60 mm mould)
// dropped from random positions in a column above the mould.
Settled settle(int threads, ElementSet* set_out = nullptr) {
  omp_set_num_threads(threads);
  MixDesign mix;
  ElementGradation g = ElementGradation::from_mix(mix, 2.5e-3);
  g.fractions.erase(g.fractions.begin());  // sand only: about a hundred elements
  Rng rng(7);
  const double volume = kMould_m * kMould_m * kMould_m;
  ElementSet set = generate_elements(g, volume, 0.5 * mix.non_fibre_kg_per_m3() * volume, rng);
  const auto x = place_spheres(set.outer_radius_m, Vec3(0, 0, 0), Vec3(kMould_m, kMould_m, 2.5 * kMould_m), rng);
  WorldConfig cfg;
  World w(cfg);
  w.set_walls(open_box_walls(Vec3::Constant(kMould_m)));
  for (size_t i = 0; i < set.size(); ++i) w.add_element(x[i], set.core_radius_m[i], set.outer_radius_m[i], set.mass_kg[i]);
  w.set_time_step(w.stable_time_step_s());
  // Come to rest: kinetic energy below 1e-6 J (a 3 g element at 2.6 cm/s), checked every 10 ms.
  while (w.time_s() < 3.0) {
    w.step(int(0.01 / w.time_step_s()));
    if (w.time_s() > 0.3 && w.kinetic_energy_J() < 1e-6) break;
  }
  if (set_out) *set_out = set;
  double mass = 0;
  for (double m : w.elements().mass_kg) mass += m;
  return {w.elements().position_m, w.kinetic_energy_J(), mass, w.time_s()};
}

TEST(Settling, ElementsPouredIntoMouldComeToRest) {
  ElementSet set;
  const Settled s = settle(2, &set);
  ASSERT_GT(set.size(), 50u);
  EXPECT_LT(s.ke_J, 1e-6) << "still moving after " << s.time_s << " s";
  EXPECT_NEAR(s.mass_kg, set.total_mass_kg, 1e-12 * set.total_mass_kg);
  double worst_core_overlap = 0, worst_wall = -1;
  for (size_t i = 0; i < s.position.size(); ++i) {
    const Vec3& p = s.position[i];
    const double rc = set.core_radius_m[i];
    // Inside the mould (open top): the aggregate core never crosses a wall.
    for (int a = 0; a < 3; ++a) worst_wall = std::max(worst_wall, rc - p[a]);
    for (int a = 0; a < 2; ++a) worst_wall = std::max(worst_wall, p[a] + rc - kMould_m);
    for (size_t j = i + 1; j < s.position.size(); ++j)
      worst_core_overlap = std::max(worst_core_overlap, rc + set.core_radius_m[j] - (p - s.position[j]).norm());
  }
  // Aggregate cores may touch (zone A) but not interpenetrate: < 2 % of the smallest core radius.
  EXPECT_LT(worst_core_overlap, 0.02 * 2.5e-3);
  EXPECT_LT(worst_wall, 0.0);
}

TEST(Settling, DeterministicAcrossThreadCounts) {
  const Settled a = settle(1), b = settle(2);
  ASSERT_EQ(a.position.size(), b.position.size());
  for (size_t i = 0; i < a.position.size(); ++i) EXPECT_EQ(a.position[i], b.position[i]) << "element " << i;
  EXPECT_EQ(a.ke_J, b.ke_J);
}

}  // namespace
}  // namespace sfrscc::core
