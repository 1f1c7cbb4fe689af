// The pair list is a device for speed only: the broad phase finds exactly the overlapping
// boxes, and the forces, hence the trajectories, do not depend on the Verlet skin (fixed or
// per body from its speed), only the number of rebuilds and listed pairs do.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <set>

#include "core/broad_phase.h"
#include "core/mix.h"
#include "core/placement.h"
#include "core/world.h"

namespace sfrscc::core {
namespace {

TEST(BroadPhase, FindsTheOverlappingBoxesButNoneWithinOneFibre) {
  // The query splits the tree's self-collision into tasks for the threads: one and three
  // threads must find the same pairs, each once.
  for (int threads : {1, 3}) {
    SCOPED_TRACE(threads);
    omp_set_num_threads(threads);
    Rng rng(11);
    BroadPhase bp;
    std::vector<uint64_t> tag;
    std::vector<std::pair<Vec3, Vec3>> box;
    auto add = [&](uint64_t t) {
      const Vec3 lo(rng.uniform(0, 0.1), rng.uniform(0, 0.1), rng.uniform(0, 0.1));
      const Vec3 hi = lo + Vec3(rng.uniform(1e-3, 0.02), rng.uniform(1e-3, 0.02), rng.uniform(1e-3, 0.02));
      tag.push_back(t);
      box.emplace_back(lo, hi);
      return bp.add_proxy(t, lo, hi);
    };
    for (uint32_t e = 0; e < 300; ++e) add(ProxyTag::element(e));
    for (uint32_t f = 0; f < 40; ++f)
      for (uint32_t c = 0; c < 9; ++c) add(ProxyTag::fibre_chunk(f, c));
    // The pairs whose boxes, each grown by pad_m, overlap.
    auto brute_force = [&](double pad_m) {
      std::set<std::pair<uint64_t, uint64_t>> s;
      for (size_t i = 0; i < tag.size(); ++i)
        for (size_t j = i + 1; j < tag.size(); ++j) {
          const bool apart = (box[i].first.array() - 2 * pad_m > box[j].second.array()).any() ||
                             (box[j].first.array() - 2 * pad_m > box[i].second.array()).any();
          const bool same_fibre = ProxyTag::is_fibre(tag[i]) && ProxyTag::is_fibre(tag[j]) &&
                                  ProxyTag::body(tag[i]) == ProxyTag::body(tag[j]);
          if (!apart && !same_fibre) s.emplace(std::min(tag[i], tag[j]), std::max(tag[i], tag[j]));
        }
      return s;
    };
    for (int round = 0; round < 4; ++round) {
      std::vector<std::pair<uint64_t, uint64_t>> found;
      bp.find_pairs(found);
      const std::set<std::pair<uint64_t, uint64_t>> got(found.begin(), found.end());
      EXPECT_EQ(got.size(), found.size()) << "a pair was reported twice";
      // Every overlap is found; a pair of boxes closer than Bullet's single-precision padding
      // (1 um per side, broad_phase.cc) may be reported as well, nothing beyond it.
      const auto expected = brute_force(0.0), loose = brute_force(2e-6);
      ASSERT_GT(expected.size(), 100u);  // the case must have overlaps to find
      for (const auto& pr : expected) EXPECT_EQ(got.count(pr), 1u) << "missed " << pr.first << "-" << pr.second << ", round " << round;
      for (const auto& pr : got) EXPECT_EQ(loose.count(pr), 1u) << "spurious " << pr.first << "-" << pr.second << ", round " << round;
      EXPECT_LE(got.size(), expected.size() + 2) << "round " << round;
      // Move every box (as a Verlet rebuild does) and query again.
      for (size_t h = 0; h < box.size(); ++h) {
        const Vec3 d(rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01));
        box[h] = {box[h].first + d, box[h].second + d};
        bp.set_aabb(int(h), box[h].first, box[h].second);
      }
      // Bodies join between queries (the pour adds elements during a cast).
      if (round == 0)
        for (uint32_t e = 300; e < 340; ++e) add(ProxyTag::element(e));
    }
  }
  omp_set_num_threads(omp_get_num_procs());
}

struct DropRun {
  std::vector<Vec3> element_x, fibre_x;
  std::vector<Quat> fibre_q;
  StepStats stats;
  size_t max_pairs = 0;
  size_t max_boundary = 0;  // StepStats::boundary_spheres
  PhaseTimes phases;         // World::phase_times at the end
};

// Elements and hooked fibres dropped from a column into an open mould: a fast stream (up to
// ~1.5 m/s at the floor) and bodies at rest on the floor, the case the per-body skin is for.
// 1,000 steps in calls of World::step(steps_per_call).
DropRun drop(double skin_min_m, double skin_max_m, double margin_skins = WorldConfig{}.broad_phase_margin_skins,
             int steps_per_call = 25, bool phase_timing = false) {
  MixDesign mix;
  ElementGradation g = ElementGradation::from_mix(mix, 2.5e-3);
  g.fractions.erase(g.fractions.begin());  // sand-sized elements only
  Rng rng(5);
  const double mould_m = 0.05;
  const double volume_m3 = mould_m * mould_m * mould_m;
  ElementSet set = generate_elements(g, volume_m3, 0.3 * mix.non_fibre_kg_per_m3() * volume_m3, rng);
  const auto x = place_spheres(set.outer_radius_m, Vec3(0, 0, 0.01), Vec3(mould_m, mould_m, 0.12), rng);
  WorldConfig cfg;
  cfg.skin_m = skin_min_m;
  cfg.skin_max_m = skin_max_m;
  cfg.broad_phase_margin_skins = margin_skins;
  World w(cfg);
  w.set_walls(open_box_walls(Vec3::Constant(mould_m)));
  const Vec3 v0(0, 0, -1.0);  // poured: the stream leaves the inlet at 1 m/s
  for (size_t i = 0; i < set.size(); ++i) w.add_element(x[i], set.core_radius_m[i], set.outer_radius_m[i], set.mass_kg[i], v0);
  FibreShape shape;
  shape.length_m = 0.03;  // short hooked fibres, so that several fit the small mould
  w.set_fibre_geometry(FibreGeometry::build(shape));
  std::vector<double> core = set.core_radius_m;
  for (const auto& pose : place_fibres(6, w.fibre_geometry(), Vec3(0, 0, 0.01), Vec3(mould_m, mould_m, 0.12), rng, x, core))
    w.add_fibre(pose.position_m, pose.orientation, v0);
  w.set_time_step(w.stable_time_step_s());
  w.set_phase_timing(phase_timing);
  DropRun r;
  for (int i = 0; i < 1000 / steps_per_call; ++i) {
    w.step(steps_per_call);
    r.max_pairs = std::max(r.max_pairs, w.stats().pairs);
    r.max_boundary = std::max(r.max_boundary, w.stats().boundary_spheres);
  }
  r.element_x = w.elements().position_m;
  r.fibre_x = w.fibres().position_m;
  r.fibre_q = w.fibres().orientation;
  r.stats = w.stats();
  r.phases = w.phase_times();
  return r;
}

TEST(PairList, TrajectoriesDoNotDependOnTheSkin) {
  const DropRun thin = drop(0.1e-3, 0.0);      // fixed 0.1 mm: rebuilds often
  const DropRun thick = drop(2.0e-3, 0.0);     // fixed 2 mm: long lists
  const DropRun adaptive = drop(0.1e-3, 5e-3);  // per body, from its speed
  ASSERT_GT(thin.stats.contacts, 10u);     // bodies did meet
  for (const DropRun* r : {&thick, &adaptive}) {
    ASSERT_EQ(r->element_x.size(), thin.element_x.size());
    for (size_t i = 0; i < thin.element_x.size(); ++i) ASSERT_EQ(r->element_x[i], thin.element_x[i]) << "element " << i;
    for (size_t f = 0; f < thin.fibre_x.size(); ++f) {
      ASSERT_EQ(r->fibre_x[f], thin.fibre_x[f]) << "fibre " << f;
      ASSERT_EQ(r->fibre_q[f].coeffs(), thin.fibre_q[f].coeffs()) << "fibre " << f;
    }
  }
  // What the skin is for: the adaptive skin rebuilds less often than the thin fixed one and
  // lists fewer pairs than the thick one.
  EXPECT_LT(adaptive.stats.rebuilds, thin.stats.rebuilds / 2);
  EXPECT_LT(adaptive.max_pairs, thick.max_pairs);
}

void expect_same_trajectories(const DropRun& ref, const DropRun& r) {
  ASSERT_EQ(ref.element_x.size(), r.element_x.size());
  for (size_t i = 0; i < ref.element_x.size(); ++i) ASSERT_EQ(ref.element_x[i], r.element_x[i]) << "element " << i;
  ASSERT_FALSE(ref.fibre_x.empty());
  for (size_t f = 0; f < ref.fibre_x.size(); ++f) {
    ASSERT_EQ(ref.fibre_x[f], r.fibre_x[f]) << "fibre " << f;
    ASSERT_EQ(ref.fibre_q[f].coeffs(), r.fibre_q[f].coeffs()) << "fibre " << f;
  }
}

// One thread adds each pair's force to its spheres in the pair loop. More threads split space
// into slabs: each thread adds the forces of its own slab's spheres, and the spheres with a
// partner in another slab are summed from their rows after the loop. Every sphere sums its
// pairs in pair order either way: the trajectories of elements and hooked fibres are
// bit-identical for 1, 2 and 3 threads, and the boundary path did run.
TEST(PairList, TrajectoriesDoNotDependOnTheThreadCount) {
  omp_set_num_threads(1);
  const DropRun one = drop(0.5e-3, 0.0);
  omp_set_num_threads(2);
  const DropRun two = drop(0.5e-3, 0.0);
  omp_set_num_threads(3);
  const DropRun three = drop(0.5e-3, 0.0);
  omp_set_num_threads(omp_get_num_procs());
  ASSERT_GT(one.stats.contacts, 10u);
  EXPECT_EQ(one.max_boundary, 0u);
  EXPECT_GT(two.max_boundary, 0u);
  EXPECT_GT(three.max_boundary, two.max_boundary / 2);
  expect_same_trajectories(one, two);
  expect_same_trajectories(one, three);
}

// World::step(n) runs its steps on one team of threads until a rebuild is due (World::run_team),
// carrying the fused end of one step and start of the next across steps and lists. How the
// steps are split into calls must change nothing: one call of 1,000 steps, calls of 25 and
// calls of one give the same bits, rebuilds and contact count, at two threads (owners, boundary
// rows, the barrier's decision) and at one.
TEST(PairList, TrajectoriesDoNotDependOnTheStepsPerCall) {
  for (const int threads : {1, 2}) {
    omp_set_num_threads(threads);
    const DropRun whole = drop(0.5e-3, 5e-3, 3.0, 1000);
    const DropRun some = drop(0.5e-3, 5e-3, 3.0, 25);
    const DropRun single = drop(0.5e-3, 5e-3, 3.0, 1);
    ASSERT_GT(whole.stats.contacts, 10u);
    ASSERT_GT(whole.stats.rebuilds, 5u);
    for (const DropRun* r : {&some, &single}) {
      EXPECT_EQ(r->stats.rebuilds, whole.stats.rebuilds) << threads << " threads";
      EXPECT_EQ(r->stats.contacts, whole.stats.contacts) << threads << " threads";
      expect_same_trajectories(whole, *r);
    }
  }
  omp_set_num_threads(omp_get_num_procs());
}

// The phase clocks (World::set_phase_timing) only read the time: with them on, two threads step
// the same bits; every thread's pair loop and the rebuilds' parts are timed, and a thread's
// phases add up to no more than World::step's wall time. Off, nothing is timed.
TEST(PairList, PhaseTimingChangesNothingAndTimesEveryPhase) {
  omp_set_num_threads(2);
  const DropRun off = drop(0.5e-3, 5e-3);
  const DropRun on = drop(0.5e-3, 5e-3, WorldConfig{}.broad_phase_margin_skins, 25, true);
  omp_set_num_threads(omp_get_num_procs());
  expect_same_trajectories(off, on);
  EXPECT_EQ(off.phases.step_s, 0.0);
  EXPECT_EQ(off.phases.rebuild_total_s, 0.0);
  const PhaseTimes& t = on.phases;
  ASSERT_EQ(t.thread_s.size(), 2u);
  EXPECT_GT(t.step_s, 0.0);
  EXPECT_GT(t.rebuild_total_s, 0.0);
  EXPECT_LE(t.rebuild_total_s, t.step_s);
  double parts_s = 0;
  for (double s : t.rebuild_s) parts_s += s;
  EXPECT_GT(t.rebuild_s[size_t(RebuildPart::kNarrow)], 0.0);
  EXPECT_GT(t.rebuild_s[size_t(RebuildPart::kHistories)], 0.0);
  EXPECT_LE(parts_s, t.rebuild_total_s * (1 + 1e-9));
  for (const auto& th : t.thread_s) {
    double sum_s = 0;
    for (double s : th) sum_s += s;
    EXPECT_GT(th[size_t(StepPhase::kPairLoop)], 0.0);
    EXPECT_GT(th[size_t(StepPhase::kBetweenForces)], 0.0);
    EXPECT_GT(th[size_t(StepPhase::kFibreSums)], 0.0);
    EXPECT_LE(sum_s, t.step_s + 1e-6);
  }
}

// The broad phase's margin changes how often its tree is queried, never the Verlet list (its
// distance test is exact): the trajectories are bit-identical with no margin (a query at every
// rebuild) and with wide ones, which query less often. Fixed 0.5 mm skin: the margin is in
// minimum skins (with per-body skins of 0.1-5 mm it would be too thin to matter).
TEST(PairList, TrajectoriesDoNotDependOnTheBroadPhaseMargin) {
  const DropRun none = drop(0.5e-3, 0.0, 0.0);
  const DropRun some = drop(0.5e-3, 0.0, 3.0);
  const DropRun wide = drop(0.5e-3, 0.0, 8.0);
  ASSERT_GT(none.stats.contacts, 10u);
  EXPECT_EQ(none.stats.broad_phase_queries, none.stats.rebuilds);
  EXPECT_LT(some.stats.broad_phase_queries, none.stats.rebuilds * 2 / 3);
  EXPECT_LT(wide.stats.broad_phase_queries, some.stats.broad_phase_queries);
  EXPECT_EQ(some.stats.rebuilds, none.stats.rebuilds);
  expect_same_trajectories(none, some);
  expect_same_trajectories(none, wide);
}

// Two straight wires side by side, closing on each other: they interact through their paste film
// from a gap of paste_film_m (0.25 mm in the shipped set). Listed at a gap of 0.6 mm, between the
// skin (0.5 mm) and skin + film: the pair must be in the list from the first build, so that the
// film force acts when the wires close to 0.2 mm before the next rebuild. (The fibre chunks'
// boxes once lacked the film: the pair was missed until the next rebuild.)
TEST(PairList, ListsWirePairsWithinTheirPasteFilm) {
  WorldConfig cfg;
  cfg.skin_m = 0.5e-3;
  cfg.skin_max_m = 0.0;  // fixed skin
  cfg.gravity_m_per_s2 = Vec3::Zero();
  cfg.sfrscc.clump_clump.paste_film_m = 0.25e-3;
  World w(cfg);
  FibreShape shape;
  shape.kind = FibreShape::Kind::kStraight;
  w.set_fibre_geometry(FibreGeometry::build(shape));
  const double r_f = w.fibre_geometry().sphere_radius_m;
  const double gap0_m = 0.6e-3;
  const int steps = 20;
  const double dt_s = 1e-5;  // below the stable limit of the wires (about 3e-5 s)
  // Each wire moves 0.2 mm in `steps` steps: less than half the skin, so no rebuild is due.
  const double v_m_per_s = 0.2e-3 / (steps * dt_s);
  w.add_fibre(Vec3(0, 0, 0), Quat::Identity(), Vec3(0, v_m_per_s, 0));
  w.add_fibre(Vec3(0, 2 * r_f + gap0_m, 0), Quat::Identity(), Vec3(0, -v_m_per_s, 0));
  w.set_time_step(dt_s);
  w.step(1);
  EXPECT_GT(w.stats().pairs, 0u) << "a wire pair within skin + film must be listed";
  w.step(steps - 1);
  const double gap_m = (w.fibres().position_m[1] - w.fibres().position_m[0]).norm() - 2 * r_f;
  ASSERT_EQ(w.stats().rebuilds, 1u);
  ASSERT_LT(gap_m, cfg.sfrscc.clump_clump.paste_film_m);
  EXPECT_GT(w.contacts_of_class(PairClass::kClumpClump), 0u) << "gap " << gap_m * 1e3 << " mm";
}

// A block of elements moving as one (a packed batch released over the mould) moves nothing
// relative to itself: the displacement test relative to the bodies' common frame rebuilds the
// list only when the frame changes (the first rebuild knows no forces yet, so no gravity), not
// every half skin of absolute travel (about 45 rebuilds in the first 10 ms here). The block passes 1 mm from a side
// wall, so the test against the walls must not count the motion along it; it lands on the
// floor at the end, and the walls' rebuilds keep it out of the floor exactly as a list rebuilt
// at every step does.
struct BlockRun {
  std::vector<Vec3> x;
  size_t rebuilds_in_flight = 0, rebuilds = 0;
};
BlockRun drop_block(double skin_m, double margin_skins) {
  WorldConfig cfg;
  cfg.model = ContactModel::kLinearHooke;  // k_n 1e4 N/m: a stable step of 3e-5 s for these spheres
  for (double& c : cfg.hooke.c_n_N_s_per_m) c = 0.1;
  cfg.skin_m = skin_m;
  cfg.skin_max_m = 0.0;
  cfg.broad_phase_margin_skins = margin_skins;
  World w(cfg);
  w.set_walls(open_box_walls(Vec3::Constant(0.15)));
  const double r_m = 2e-3, m_kg = 1e-4;
  const Vec3 v0(0, 0.4, -0.6);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      for (int k = 0; k < 6; ++k)  // 1 mm gaps: x from 3 mm, 1 mm from the wall x = 0
        w.add_element(Vec3(3e-3 + 5e-3 * i, 0.02 + 5e-3 * j, 0.022 + 5e-3 * k), r_m, r_m, m_kg, v0);
  w.set_time_step(3e-5);
  BlockRun r;
  w.step(330);  // 10 ms: 6 mm down, 4 mm along the wall, 14 mm above the floor
  // (lands at about 27 ms, then rests on the floor)
  r.rebuilds_in_flight = w.stats().rebuilds;
  w.step(1170);
  r.rebuilds = w.stats().rebuilds;
  r.x = w.elements().position_m;
  return r;
}

TEST(PairList, ABlockMovingAsOneRebuildsOnlyWhenItsFrameChanges) {
  const BlockRun block = drop_block(0.5e-3, 3.0);
  EXPECT_LE(block.rebuilds_in_flight, 3u);
  // The reference: a thin skin, rebuilt every few steps, and a query at every rebuild.
  const BlockRun thin = drop_block(0.2e-3, 0.0);
  EXPECT_GT(thin.rebuilds, block.rebuilds);
  ASSERT_EQ(block.x.size(), thin.x.size());
  for (size_t i = 0; i < block.x.size(); ++i) ASSERT_EQ(block.x[i], thin.x[i]) << "element " << i;
  double z_min = 1;
  for (const Vec3& x : block.x) z_min = std::min(z_min, x.z());
  EXPECT_GT(z_min, 0.5 * 2e-3) << "the block went into the floor";
}

}  // namespace
}  // namespace sfrscc::core
