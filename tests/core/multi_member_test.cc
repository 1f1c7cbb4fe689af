// Fibres with many member spheres in contact at once, at the shipped time step: a fibre pressed
// flat on the formwork, a fibre lying on a bed of elements, two parallel wires pressed together.
// The body then sees tens to 131 member springs and dashpots in parallel; each must come to rest
// without gaining energy (docs/model.md §3.3).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "core/world.h"

namespace sfrscc::core {
namespace {

// The step the shipped casts run at: dt auto for the calibrated C1 cast (docs/model.md §3.3),
// set by the lightest elements, far below the fibres' own single-contact limit.
constexpr double kShippedStep_s = 3.4e-5;
constexpr double kRun_s = 0.6;

// The fibre laws of the shipped scenarios (the contact section of scenarios/c1.yaml).
WorldConfig shipped_config(double gravity_m_per_s2) {
  WorldConfig c;
  c.gravity_m_per_s2 = Vec3(0, 0, -gravity_m_per_s2);
  c.sfrscc.ball_clump.c_n_N_s_per_m = c.sfrscc.ball_clump.c_hard_N_s_per_m = 0.2;
  c.sfrscc.clump_clump.c_n_N_s_per_m = c.sfrscc.clump_clump.c_hard_N_s_per_m = 0.1;
  c.sfrscc.clump_wall.c_n_N_s_per_m = c.sfrscc.clump_wall.c_hard_N_s_per_m = 0.2;
  return c;
}

FibreGeometry straight_fibre() {
  FibreShape s;
  s.kind = FibreShape::Kind::kStraight;
  return FibreGeometry::build(s);
}

struct RestResult {
  double late_speed_m_per_s = 0;  // largest fibre speed over the second half
  double energy_gain_J = 0;       // largest rise of KE + potential energy above the start
  double worst_penetration_m = 0; // deepest steel overlap of a hard limit
};

// Steps `w` for kRun_s at kShippedStep_s, sampling every 10 steps. The potential is that of the
// (scaled) gravity on the fibres; the start is at rest, so any rise of KE + potential is energy
// created by the integration.
RestResult run(World& w, double g_m_per_s2, const std::function<double()>& penetration_m) {
  // The shipped step, or dt auto of this world where that is smaller (the straight fibre's
  // clump-clump contact allows 3.29e-5 s).
  w.set_time_step(std::min(kShippedStep_s, w.stable_time_step_s()));
  const double m = w.fibre_geometry().mass_kg;
  auto energy = [&] {
    double e = w.kinetic_energy_J();
    for (const Vec3& x : w.fibres().position_m) e += m * g_m_per_s2 * x.z();
    return e;
  };
  const double e0 = energy();
  RestResult r;
  const int samples = int(std::lround(kRun_s / w.time_step_s() / 10));
  for (int i = 0; i < samples; ++i) {
    w.step(10);
    r.energy_gain_J = std::max(r.energy_gain_J, energy() - e0);
    r.worst_penetration_m = std::max(r.worst_penetration_m, penetration_m());
    if (2 * i >= samples)
      for (const Vec3& v : w.fibres().velocity_m_per_s) r.late_speed_m_per_s = std::max(r.late_speed_m_per_s, v.norm());
  }
  return r;
}

// The loads of a fibre on its projected area: own weight, and about 60, 150 and 280 mm of
// concrete (the bottom of the 150 mm cube carries about 0.16 N per fibre).
constexpr double kLoads_N[] = {0.0, 0.061, 0.163, 0.306};

double gravity_for(double load_N, double fibre_mass_kg) { return load_N > 0 ? load_N / fibre_mass_kg : 9.81; }

// At rest (`still`): slower than 1 mm/s over the second half (the unstable integration read
// 0.05-0.28 m/s flat on the formwork, 120-930 m/s for the wires, at 3.29e-5 s);
// no energy created beyond rounding (1e-9 J against ~1e-5 J of potential released).
void expect_at_rest(const RestResult& r, const char* what, double load_N, bool still = true) {
  std::printf("%s load %.3f N: late speed %.3e m/s, energy gain %.3e J, penetration %.3e m\n", what, load_N,
              r.late_speed_m_per_s, r.energy_gain_J, r.worst_penetration_m);
  if (still) {
    EXPECT_LT(r.late_speed_m_per_s, 1e-3) << what << " load " << load_N << " N";
  }
  EXPECT_LT(r.energy_gain_J, 1e-9) << what << " load " << load_N << " N";
  EXPECT_LT(r.worst_penetration_m, 0.5 * 0.375e-3) << what << " load " << load_N << " N";  // half the wire radius
}

TEST(MultiMemberContact, FibrePressedFlatOnTheFormworkComesToRest) {
  const FibreGeometry fg = straight_fibre();
  for (const double load : kLoads_N) {
    const double g = gravity_for(load, fg.mass_kg);
    World w(shipped_config(g));
    w.set_fibre_geometry(fg);
    w.add_wall(Wall{Vec3::UnitZ(), 0.0});
    w.add_fibre(Vec3(0.05, 0.05, fg.sphere_radius_m), Quat::Identity());  // steel just touching, all 131 members
    const RestResult r = run(w, g, [&] {
      double p = 0;
      for (const Vec3& x : w.fibres().member_position_m) p = std::max(p, fg.sphere_radius_m - x.z());
      return p;
    });
    expect_at_rest(r, "flat on the formwork", load);
  }
}

// A row of five fixed elements (cores 5 mm, paste 3 mm, touching), the fibre along the row on
// top, in their paste layers 0.5 mm above the cores: it sinks onto the cores, the hard limits.
TEST(MultiMemberContact, FibreOnABedOfElementsComesToRest) {
  const FibreGeometry fg = straight_fibre();
  const double rc = 5e-3, ro = 8e-3, rf = fg.sphere_radius_m;
  for (const double load : {0.061, 0.306}) {
    const double g = gravity_for(load, fg.mass_kg);
    World w(shipped_config(g));
    w.set_fibre_geometry(fg);
    for (int i = -2; i <= 2; ++i) {
      const uint32_t e = w.add_element(Vec3(0.05 + i * 2 * ro, 0.05, 0.05), rc, ro, 2420 * 4.0 / 3.0 * kPi * ro * ro * ro);
      w.set_element_fixed(e, true);
    }
    w.add_fibre(Vec3(0.05 + 0.25 * ro, 0.05, 0.05 + rc + rf + 0.5e-3), Quat::Identity());
    const RestResult r = run(w, g, [&] {
      double p = 0;
      for (size_t e = 0; e < w.elements().size(); ++e)
        for (const Vec3& x : w.fibres().member_position_m)
          p = std::max(p, rc + rf - (x - w.elements().position_m[e]).norm());
      return p;
    });
    expect_at_rest(r, "on a bed of elements", load);
  }
}

// Wire A flat on the formwork, wire B flat on A, parallel, steel on steel: each member of B in
// the paste films of three members of A (391 clump-clump films) over 131 clump-wall ones. With
// the films' springs k_num unshared, the stack's stiffest modes (B against A, in translation
// and pitch) reach omega dt = 2.7 (films elastic) / 2.4 (flowing) at 3.29e-5 s, beyond 2: it
// then moves at 0.016 m/s late and gains 7.6e-6 J at 0.061 N (and comes to rest at 0.8 x the
// step, omega dt 1.9). Shared per fibre and class (core/pair_laws.h), the single-contact step
// bounds it.
TEST(MultiMemberContact, ParallelWiresPressedTogetherComeToRest) {
  const FibreGeometry fg = straight_fibre();
  const double rf = fg.sphere_radius_m;
  for (const double load : {0.061, 0.163}) {
    const double g = gravity_for(load, fg.mass_kg);
    World w(shipped_config(g));
    w.set_fibre_geometry(fg);
    w.add_wall(Wall{Vec3::UnitZ(), 0.0});
    w.add_fibre(Vec3(0.05, 0.05, rf), Quat::Identity());
    w.add_fibre(Vec3(0.05, 0.05, 3 * rf), Quat::Identity());
    const size_t M = fg.member_m.size();
    const RestResult r = run(w, g, [&] {
      double p = 0;
      const auto& x = w.fibres().member_position_m;
      for (size_t k = 0; k < M; ++k) p = std::max({p, rf - x[k].z(), 2 * rf - (x[M + k] - x[k]).norm()});
      return p;
    });
    // B on A is an unstable equilibrium: under the larger load B rolls off A's side, a motion
    // that releases potential energy (2e-2 m/s with no energy gained), so only the lighter load
    // is held to rest.
    expect_at_rest(r, "parallel wires", load, load < 0.1);
    // At rest, B still lies on A: every member of B in the films of A's three nearest.
    if (load < 0.1) {
      EXPECT_EQ(w.contacts_of_class(PairClass::kClumpClump), 3 * M - 2);
    }
  }
}

}  // namespace
}  // namespace sfrscc::core
