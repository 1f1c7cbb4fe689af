// Simulated single contacts in the World, against their analytic values (docs/validation.md):
// restitution sweeps of the Kelvin laws, and a block (a straight fibre) on an incline.
#include <gtest/gtest.h>

#include <cmath>

#include "core/world.h"

namespace sfrscc::core {
namespace {

constexpr double kSpeed_m_per_s = 0.1;
constexpr double kContactTime_s = 1e-3;

struct Impact {
  double restitution;
  bool with_wall;
};

class KelvinRestitution : public ::testing::TestWithParam<Impact> {};

// Head-on impact without gravity; the measured e = -v_rel,out / v_rel,in after the contact
// ended must equal the e the law was set from (contact ends at zero overlap of the pastes).
TEST_P(KelvinRestitution, MatchesPrescribedWithin1e3) {
  const auto [e, with_wall] = GetParam();
  WorldConfig cfg;
  cfg.gravity_m_per_s2 = Vec3::Zero();
  const double rc = 4e-3, ro = 7e-3, m = 3e-3;
  const double m_eff = with_wall ? m : m / 2;
  const KelvinParams k = kelvin_from_restitution(m_eff, kContactTime_s, e);
  cfg.sfrscc.ball_wall = k;
  cfg.sfrscc.ball_ball.kelvin = k;
  cfg.sfrscc.ball_ball.bridge_yield_stress_Pa = 0.0;  // no bridge: a plain Kelvin contact
  World w(cfg);
  if (with_wall) {
    w.add_wall(Wall{Vec3::UnitZ(), 0.0});
    w.add_element(Vec3(0, 0, ro + 1e-5), rc, ro, m, Vec3(0, 0, -kSpeed_m_per_s));
  } else {
    w.add_element(Vec3(0, 0, 0), rc, ro, m, Vec3(0, 0, 0.5 * kSpeed_m_per_s));
    w.add_element(Vec3(0, 0, 2 * ro + 1e-5), rc, ro, m, Vec3(0, 0, -0.5 * kSpeed_m_per_s));
  }
  w.set_time_step(kContactTime_s / 2000);
  w.step(int(3 * kContactTime_s / w.time_step_s()));
  const auto& v = w.elements().velocity_m_per_s;
  const double v_out = with_wall ? v[0].z() : v[1].z() - v[0].z();
  EXPECT_NEAR(v_out / kSpeed_m_per_s, e, 1e-3);
}

INSTANTIATE_TEST_SUITE_P(Sweep, KelvinRestitution,
                         ::testing::Values(Impact{0.1, true}, Impact{0.25, true}, Impact{0.5, true}, Impact{0.75, true},
                                           Impact{0.95, true}, Impact{0.1, false}, Impact{0.25, false},
                                           Impact{0.5, false}, Impact{0.75, false}, Impact{0.95, false}),
                         [](const auto& info) {
                           return std::string(info.param.with_wall ? "BallWall_e" : "BallBall_e") +
                                  std::to_string(int(std::lround(info.param.restitution * 100)));
                         });

// A straight steel fibre lying along the slope on a formwork wall (it cannot roll downhill):
// sticks below atan(mu) and slides with g (sin t - mu cos t) above it (Coulomb, mu = 0.7 for
// steel on the wall: inner phases).
double slide_acceleration(double angle_deg, double* displacement_m = nullptr) {
  WorldConfig cfg;
  const double t = angle_deg * kPi / 180;
  cfg.gravity_m_per_s2 = 9.81 * Vec3(std::sin(t), 0, -std::cos(t));
  // Slider strong enough that only the Coulomb criterion limits the shear.
  cfg.sfrscc.tangential_clump_wall = {2e3, 1.0, 1.0};
  World w(cfg);
  FibreShape shape;
  shape.kind = FibreShape::Kind::kStraight;
  w.set_fibre_geometry(FibreGeometry::build(shape));
  w.add_wall(Wall{Vec3::UnitZ(), 0.0});
  w.add_fibre(Vec3(0, 0, shape.diameter_m / 2 - 1e-8), Quat::Identity());
  w.set_time_step(2e-5);
  // The fibre is laid on the film stress-free: its weight then loads the normal springs from
  // zero, and the normal force swings between 0 and twice its static value (the film below its
  // bond is the spring alone) until the hard limit's dashpot damps it, e-folding time
  // 2 m/c_hard = 42 ms at the default c_hard 0.01 N s/m. While it swings, the Coulomb cap drops
  // with it and the fibre creeps (16 um over the first 70 ms with the films' shared spring,
  // amplitude W cos t/(k_num + k_hard) = 0.15 um). 0.15 s: the normal contacts settle.
  w.step(7500);
  const double x0 = w.fibres().position_m[0].x(), v0 = w.fibres().velocity_m_per_s[0].x();
  w.step(2500);
  const double v1 = w.fibres().velocity_m_per_s[0].x();
  if (displacement_m) *displacement_m = w.fibres().position_m[0].x() - x0;
  return (v1 - v0) / 0.05;
}

TEST(Incline, SticksBelowFrictionAngle) {
  double dx = 0;
  const double a = slide_acceleration(30.0, &dx);  // atan(0.7) = 35.0 deg
  EXPECT_NEAR(a, 0.0, 1e-3);
  EXPECT_LT(std::abs(dx), 1e-5);  // elastic jitter only; sliding at 40 deg covers ~1 mm here
}

TEST(Incline, SlidesWithCoulombAccelerationAbove) {
  for (double deg : {40.0, 50.0}) {
    const double t = deg * kPi / 180;
    const double expected = 9.81 * (std::sin(t) - 0.7 * std::cos(t));
    EXPECT_NEAR(slide_acceleration(deg), expected, 0.01 * expected) << deg << " deg";
  }
}

}  // namespace
}  // namespace sfrscc::core
