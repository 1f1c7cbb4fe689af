// The conical (frustum) formwork wall of the slump-flow test and moving walls: distance and
// normal against a brute-force search over the surface, the rims, the prescribed motion, and
// the wall's velocity entering the contact (a lifting wall drags an element by friction).
#include <gtest/gtest.h>

#include <cmath>

#include "core/random.h"
#include "core/walls.h"
#include "core/world.h"

namespace sfrscc::core {
namespace {

// The Abrams cone of EN 12350-8: base Ø 200 mm, top Ø 100 mm, height 300 mm.
Frustum abrams() { return Frustum{}; }

// Half-angle of the cone: tan(alpha) = (R_b - R_t)/H = 50/300.
const double kCosAlpha = 0.3 / std::hypot(0.3, 0.05), kSinAlpha = 0.05 / std::hypot(0.3, 0.05);

TEST(FrustumWall, DistanceAndNormalInsideAndOutside) {
  const Wall w = frustum_wall(abrams());
  Vec3 n;
  // Inside at mid-height, 50 mm off the axis: the wall is at r = 75 mm there; the distance
  // is measured perpendicular to the slanted generatrix: 25 mm x cos(alpha).
  EXPECT_NEAR(wall_distance_m(w, Vec3(0.05, 0, 0.15), n), 0.025 * kCosAlpha, 1e-12);
  // The normal points from the wall to the point: inwards and down (the cone's inner face
  // looks down on the concrete).
  EXPECT_NEAR((n - Vec3(-kCosAlpha, 0, -kSinAlpha)).norm(), 0.0, 1e-12);
  // Outside at the same height, 100 mm off the axis, along y: outwards and up.
  EXPECT_NEAR(wall_distance_m(w, Vec3(0, 0.1, 0.15), n), 0.025 * kCosAlpha, 1e-12);
  EXPECT_NEAR((n - Vec3(0, kCosAlpha, kSinAlpha)).norm(), 0.0, 1e-12);
  // Below the lower rim and above the upper rim: the distance is to the rim circle.
  EXPECT_NEAR(wall_distance_m(w, Vec3(0.1, 0, -0.02), n), 0.02, 1e-12);
  EXPECT_NEAR((n - Vec3(0, 0, -1)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(wall_distance_m(w, Vec3(0, -0.05, 0.32), n), 0.02, 1e-12);
  EXPECT_NEAR((n - Vec3(0, 0, 1)).norm(), 0.0, 1e-12);
  // On the axis: far from the shell, a finite unit normal.
  EXPECT_NEAR(wall_distance_m(w, Vec3(0, 0, 0.15), n), 0.075 * kCosAlpha, 1e-12);
  EXPECT_NEAR(n.norm(), 1.0, 1e-12);
}

TEST(FrustumWall, MatchesBruteForceSurfaceSearchAndGradient) {
  Frustum f = abrams();
  f.base_centre_m = Vec3(0.3, -0.2, 0.05);  // off the origin: the centre must be honoured
  const Wall w = frustum_wall(f);
  Rng rng(3);
  for (int trial = 0; trial < 40; ++trial) {
    const Vec3 x = f.base_centre_m + Vec3(rng.uniform(-0.15, 0.15), rng.uniform(-0.15, 0.15), rng.uniform(-0.05, 0.35));
    Vec3 n;
    const double d = wall_distance_m(w, x, n);
    // Brute force: the nearest of a fine mesh of surface points (600 x 600).
    double best = 1e9;
    for (int i = 0; i <= 600; ++i) {
      const double s = i / 600.0, r = f.base_radius_m + s * (f.top_radius_m - f.base_radius_m), z = s * f.height_m;
      for (int j = 0; j < 600; ++j) {
        const double phi = 2 * kPi * j / 600.0;
        best = std::min(best, (x - f.base_centre_m - Vec3(r * std::cos(phi), r * std::sin(phi), z)).norm());
      }
    }
    // Mesh spacing 0.5 mm along the generatrix, 1.05 mm around: the nearest mesh point is
    // within 0.6 mm of the nearest surface point.
    ASSERT_NEAR(d, best, 6e-4) << "point " << x.transpose();
    ASSERT_LE(d, best + 1e-12);  // the exact distance is never above a sampled one
    // The normal is the gradient of the distance (central differences).
    const double h = 1e-7;
    Vec3 grad;
    for (int a = 0; a < 3; ++a) {
      Vec3 e = Vec3::Zero();
      e[a] = h;
      grad[a] = (wall_distance_m(w, x + e) - wall_distance_m(w, x - e)) / (2 * h);
    }
    ASSERT_NEAR((grad - n).norm(), 0.0, 1e-5) << "point " << x.transpose();
  }
}

TEST(FrustumWall, PrescribedLiftMovesSurfaceAndSetsVelocity) {
  WallMotion lift;
  lift.velocity_m_per_s = Vec3(0, 0, 0.15);  // 300 mm in 2 s
  lift.start_s = 1.0;
  lift.end_s = 3.0;
  Wall w = frustum_wall(abrams(), lift);
  const Wall fixed = frustum_wall(abrams());
  const Vec3 x(0.05, 0.02, 0.1);
  set_wall_time(w, 0.5);  // before the lift: at rest in its initial pose
  EXPECT_EQ(w.velocity_m_per_s, Vec3::Zero());
  EXPECT_EQ(wall_distance_m(w, x), wall_distance_m(fixed, x));
  set_wall_time(w, 2.0);  // half way: raised by 150 mm, moving
  EXPECT_NEAR((w.displacement_m - Vec3(0, 0, 0.15)).norm(), 0.0, 1e-15);
  EXPECT_EQ(w.velocity_m_per_s, lift.velocity_m_per_s);
  EXPECT_NEAR(wall_distance_m(w, x), wall_distance_m(fixed, x - Vec3(0, 0, 0.15)), 1e-15);
  set_wall_time(w, 5.0);  // after the lift: raised by 300 mm, at rest
  EXPECT_NEAR(w.displacement_m.z(), 0.3, 1e-15);
  EXPECT_EQ(w.velocity_m_per_s, Vec3::Zero());
}

TEST(FrustumWall, BadGeometryIsRefusedWithTheValues) {
  Frustum f = abrams();
  f.height_m = 0;
  try {
    frustum_wall(f);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("height 0 m"), std::string::npos) << e.what();
  }
}

// An element pressed against the inside of a vertical cylindrical shell (a frustum with equal
// radii) by a radial body force; the shell rises at V = 0.15 m/s. Only the wall's velocity in
// the contact's relative velocity can pull the element up. Friction at the contact point both
// lifts and spins the sphere until the contact point moves with the wall (rolling on it):
// linear impulse J gives v = J/m, angular J l/I, and v + w l = V with I = 2/5 m R^2 and lever
// arm l = R - overlap, so v = V / (1 + m l^2 / I) = V / (1 + 2.5 (l/R)^2) ~ 2/7 V.
double element_vertical_speed_after_lift(const Vec3& wall_velocity_m_per_s) {
  WorldConfig cfg;
  cfg.gravity_m_per_s2 = Vec3(9.81, 0, 0);  // presses the element onto the shell at +x
  World world(cfg);
  Frustum cyl;
  cyl.base_radius_m = cyl.top_radius_m = 0.1;
  cyl.height_m = 0.3;
  WallMotion m;
  m.velocity_m_per_s = wall_velocity_m_per_s;
  m.end_s = 10.0;
  world.add_wall(frustum_wall(cyl, m));
  const double r_core = 5e-3, r_out = 8e-3, mass = 5e-3;
  // Resting against the shell: the paste gap closed by its weight, k_n overlap = m g.
  const double overlap = mass * 9.81 / cfg.sfrscc.ball_wall.k_n_N_per_m;
  world.add_element(Vec3(0.1 - r_out + overlap, 0, 0.1), r_core, r_out, mass);
  world.set_time_step(world.stable_time_step_s());
  world.step(int(0.3 / world.time_step_s()));
  return world.elements().velocity_m_per_s[0].z();
}

TEST(MovingWall, LiftedShellDragsTouchingElementIntoRolling) {
  const double V = 0.15, r_out = 8e-3, overlap = 5e-3 * 9.81 / WorldConfig{}.sfrscc.ball_wall.k_n_N_per_m;
  const double l_over_r = (r_out - overlap) / r_out;
  const double v = element_vertical_speed_after_lift(Vec3(0, 0, V));
  EXPECT_NEAR(v, V / (1 + 2.5 * l_over_r * l_over_r), 0.02 * V / 3.5);
  // Control: the same shell at rest leaves the element where it is.
  EXPECT_NEAR(element_vertical_speed_after_lift(Vec3::Zero()), 0.0, 1e-9);
}

// The wall's velocity also enters the normal rate: a floor rising under a resting element
// pushes it up at the floor's speed, without lag growing in time (the dashpot sees the
// relative approach, not the element's own speed).
TEST(MovingWall, RisingPlateCarriesElementAtItsSpeed) {
  WorldConfig cfg;
  World world(cfg);
  Wall floor = plane_wall(Vec3::UnitZ(), 0.0);
  floor.motion.velocity_m_per_s = Vec3(0, 0, 0.05);
  floor.motion.end_s = 10.0;
  world.add_wall(floor);
  const double mass = 5e-3, r_out = 8e-3;
  world.add_element(Vec3(0, 0, r_out - mass * 9.81 / cfg.sfrscc.ball_wall.k_n_N_per_m), 5e-3, r_out, mass);
  world.set_time_step(world.stable_time_step_s());
  world.step(int(0.5 / world.time_step_s()));
  const double t = world.time_s();
  EXPECT_NEAR(world.elements().velocity_m_per_s[0].z(), 0.05, 1e-3);
  // Riding on the plate at its resting overlap m g / k_n (4.9 um): had the dashpot seen the
  // element's own speed instead of the approach, it would pull with C_n v and sit C_n v / k_n
  // (3.5 um) deeper. The start-up oscillation has decayed (zeta omega t = 35).
  EXPECT_NEAR(world.elements().position_m[0].z(), 0.05 * t + r_out - mass * 9.81 / cfg.sfrscc.ball_wall.k_n_N_per_m, 5e-7);
}

}  // namespace
}  // namespace sfrscc::core
