// The pair-law table (core/pair_laws.h) and the stable step of a model (core/stable_step.h).
#include <gtest/gtest.h>

#include <cmath>

#include "core/fibre_geometry.h"
#include "core/pair_laws.h"
#include "core/stable_step.h"
#include "core/world.h"

namespace sfrscc::core {
namespace {

// A pair as the laws read it (the accessor of the pair loop): two spheres of given radii.
struct TestPair {
  double ra_m, rb_m;
  double core_a, core_b;
  SixZoneLaw law;
  double core_a_m() const { return core_a; }
  double core_b_m() const { return core_b; }
  const SixZoneLaw& six_zone() const { return law; }
  double share = 1.0;  // one member contact near the hard limit
  double fibre_share(int) const { return share; }
};

// Two elements (core 4 mm, outer 7 mm and core 6 mm, outer 9 mm), or the fibre wire r_f.
TestPair pair_of(const WorldConfig& c, PairClass cls) {
  constexpr double r_f = 0.375e-3;
  const bool member_a = cls == PairClass::kClumpClump || cls == PairClass::kClumpWall;
  const bool member_b = cls == PairClass::kBallClump || cls == PairClass::kClumpClump;
  const bool wall = cls == PairClass::kBallWall || cls == PairClass::kClumpWall;
  TestPair p{member_a ? r_f : 7e-3, wall ? 0.0 : (member_b ? r_f : 9e-3), 4e-3, 6e-3, {}, 1.0};
  p.law = SixZoneLaw::resolve(c.sfrscc.ball_ball, 4e-3, 7e-3, 6e-3, 9e-3);
  return p;
}

// Every law of the table, in both models: no force and no contact beyond its reach (the pair
// loop skips the law there), approaching and separating, with a bridge or a slider in the
// history. A law acting beyond its reach would lose that force.
TEST(PairLaws, NoForceBeyondTheReach) {
  for (ContactModel model : {ContactModel::kSfrscc, ContactModel::kLinearHooke}) {
    WorldConfig c;
    c.model = model;
    c.hooke.c_n_N_s_per_m[0] = c.hooke.c_n_N_s_per_m[3] = 0.3;
    const LawStep step(c, 1e-5);
    for (int k = 0; k < kPairClassCount; ++k) {
      const PairClass cls = PairClass(k);
      const TestPair p = pair_of(c, cls);
      visit_pair_law(model, cls, [&](auto law) {
        using Law = decltype(law);
        const double reach = Law::reach_m(step, p);
        ASSERT_GT(reach, 0.0);
        for (double rate : {-0.5, 0.0, 0.5}) {
          ContactHistory h;
          h.bridge = 1;
          h.touching = 1;
          h.normal_plastic_m = 1e-4;
          const NormalContact n = Law::normal(step, p, reach * (1 + 1e-12), rate, h);
          EXPECT_FALSE(n.touching) << pair_class_name(cls) << " model " << int(model) << " rate " << rate;
          EXPECT_EQ(n.f_n_N, 0.0) << pair_class_name(cls) << " model " << int(model) << " rate " << rate;
        }
        // Just inside: in contact (the reach is not wider than the law needs).
        ContactHistory h;
        h.bridge = 1;
        const NormalContact in = Law::normal(step, p, reach * (1 - 1e-6), 0.0, h);
        EXPECT_TRUE(in.touching) << pair_class_name(cls) << " model " << int(model);
      });
    }
  }
}

// The Verlet list looks list_pad_m beyond the outer surfaces: that covers every law's reach.
TEST(PairLaws, ListPadCoversTheReach) {
  for (ContactModel model : {ContactModel::kSfrscc, ContactModel::kLinearHooke}) {
    WorldConfig c;
    c.model = model;
    const LawStep step(c, 1e-5);
    for (int k = 0; k < kPairClassCount; ++k) {
      const PairClass cls = PairClass(k);
      const TestPair p = pair_of(c, cls);
      // Ball-ball: the largest element's pad (World::element_interaction_radius uses the max).
      const double pad = std::max(list_pad_m(c, cls, 4e-3, 7e-3), list_pad_m(c, cls, 6e-3, 9e-3));
      const double reach = visit_pair_law(model, cls, [&](auto law) { return decltype(law)::reach_m(step, p); });
      EXPECT_LE(reach, p.ra_m + p.rb_m + pad + 1e-15) << pair_class_name(cls) << " model " << int(model);
    }
  }
}

// Clump-clump and clump-wall: n member contacts at a share 1/n of their fibre's springs (n in
// the film) together have the stiffness of one contact, film and hard limit: the spring the
// stable step checks (springs().k_n). Share 1 is the unshared law.
TEST(PairLaws, FibreFilmAndHardLimitAreSharedByTheMembers) {
  WorldConfig c;
  const double dt = 3.4e-5;
  const LawStep step(c, dt);
  for (const PairClass cls : {PairClass::kClumpClump, PairClass::kClumpWall}) {
    visit_pair_law(c.model, cls, [&](auto law) {
      using Law = decltype(law);
      TestPair p = pair_of(c, cls);
      const double touch_m = p.ra_m + p.rb_m;  // steel just touching: the film squeezed whole
      const CriticalSprings springs = Law::springs(c);
      const BinghamParams& bp = cls == PairClass::kClumpClump ? c.sfrscc.clump_clump : c.sfrscc.clump_wall;
      for (const int n : {1, 3, 131}) {
        p.share = 1.0 / n;
        // The film: stress-free at first touch, then pressed by d, elastic while n-shared
        // k_num d stays below bond_n (d = 1e-9 m: k_num d = 2e-6 N < 2e-5 N).
        ContactHistory h;
        EXPECT_EQ(Law::normal(step, p, touch_m + 1e-6, 0.0, h).f_n_N, 0.0);
        h.touching = 1;
        const double d = 1e-9;
        const double film_N = n * Law::normal(step, p, touch_m + 1e-6 - d, 0.0, h).f_n_N;
        EXPECT_NEAR(film_N / d, bp.k_num_N_per_m, 1e-6 * bp.k_num_N_per_m) << pair_class_name(cls) << " n " << n;
        // The hard limit behind it, with the film flowing at its bond.
        ContactHistory hh;
        hh.touching = 1;
        hh.normal_plastic_m = bp.paste_film_m + 1e-6 - bp.bond_n_N * n / bp.k_num_N_per_m;  // film at bond
        const double steel_m = 1e-6;
        const double hard_N = n * Law::normal(step, p, touch_m - steel_m, 0.0, hh).f_n_N - n * bp.bond_n_N;
        EXPECT_NEAR(hard_N / steel_m, bp.k_hard_N_per_m, 1e-6 * bp.k_hard_N_per_m) << pair_class_name(cls) << " n " << n;
        EXPECT_EQ(springs.k_n_N_per_m, bp.k_num_N_per_m + bp.k_hard_N_per_m);
      }
    });
  }
}

// The textbook critical step of a damped oscillator under central differences.
double textbook_step_s(double k, double m, double c) {
  const double w = std::sqrt(k / m), z = c / (2 * std::sqrt(k * m));
  return 2 / w * (std::sqrt(1 + z * z) - z);
}

TEST(StableStep, BenchmarkSpheresFromTheFormula) {
  WorldConfig c;
  c.model = ContactModel::kLinearHooke;
  c.hooke.c_n_N_s_per_m[0] = 1.08;
  c.hooke.c_n_N_s_per_m[3] = 1.53;
  c.hooke.k_t_N_per_m = c.hooke.k_n_N_per_m;  // the tangential spring (rolling mass 2m/7) sets the step
  const double m = 1.2566e-3;
  const double expected = c.dt_safety * std::min({textbook_step_s(c.hooke.k_n_N_per_m, m / 2, 1.08),
                                                  textbook_step_s(c.hooke.k_n_N_per_m, m, 1.53),
                                                  textbook_step_s(c.hooke.k_t_N_per_m, 2 * m / 7 / 2, 0)});
  ASSERT_EQ(expected, c.dt_safety * textbook_step_s(c.hooke.k_t_N_per_m, 2 * m / 7 / 2, 0));
  EXPECT_NEAR(stable_time_step_s(c, body_masses(c, {m, 2 * m}, nullptr)), expected, 1e-12 * expected);
  EXPECT_EQ(stable_time_step_s(c, body_masses(c, {}, nullptr)), 1.0);  // nothing to collide
}

// The free function needs no World and gives the World's limit for the same bodies; a fixed
// element does not count (World), the lightest free one does.
TEST(StableStep, IsAFunctionOfTheModelAndTheBodies) {
  for (bool resolve_spin : {false, true}) {
    WorldConfig c;
    c.resolve_fibre_spin = resolve_spin;
    const FibreGeometry g = FibreGeometry::build(FibreShape{});
    World w(c);
    w.set_fibre_geometry(g);
    w.add_element(Vec3(0, 0, 0.01), 3e-3, 6e-3, 2e-3);
    w.add_element(Vec3(0, 0, 0.03), 2e-3, 5e-3, 1e-3);
    w.add_element(Vec3(0, 0, 0.05), 1e-3, 4e-3, 0.2e-3);
    w.set_element_fixed(2, true);
    EXPECT_EQ(w.stable_time_step_s(), stable_time_step_s(c, body_masses(c, {2e-3, 1e-3}, nullptr)));
    w.add_fibre(Vec3(0.05, 0, 0.05), Quat::Identity());
    const double with_fibre = stable_time_step_s(c, body_masses(c, {2e-3, 1e-3}, &g));
    EXPECT_EQ(w.stable_time_step_s(), with_fibre);
    EXPECT_LT(with_fibre, stable_time_step_s(c, body_masses(c, {2e-3, 1e-3}, nullptr)));
  }
}

}  // namespace
}  // namespace sfrscc::core
