// The mortar's drag on the fibres (core/mortar.h) against analytic results: the field of a
// linear velocity, backward Euler's exact steady state, Stokes-like terminal sinking with the
// slender-body coefficient, carriage by a uniform flow, free fall where there is no concrete,
// and Jeffery's rotation of a rod in simple shear (cot phi = cot phi0 + gamma_dot t).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>

#include "core/mortar.h"
#include "core/world.h"

namespace sfrscc::core {
namespace {

TEST(MortarField, InterpolatesALinearVelocityFieldExactly) {
  // Elements on the nodes of a 10 mm lattice moving with u = G x: inside the lattice the
  // cloud-in-cell field is G x at any point (trilinear weights reproduce linear functions).
  Mat3 G;
  G << 0.5, 2.0, -1.0, 0.0, -0.3, 4.0, 1.5, 0.2, 0.1;
  std::vector<Vec3> x, v;
  std::vector<double> m, vol;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      for (int k = 0; k < 6; ++k) {
        x.emplace_back(0.01 * i, 0.01 * j, 0.01 * k);
        v.push_back(G * x.back());
        m.push_back(1e-3);
        vol.push_back(2e-7);
      }
  MortarField f;
  f.build(x, v, m, vol, 0.01);
  for (const Vec3& p : {Vec3(0.012, 0.023, 0.031), Vec3(0.0251, 0.0049, 0.04), Vec3(0.03, 0.03, 0.03)}) {
    const MortarField::Sample s = f.sample(p);
    EXPECT_LT((s.velocity_m_per_s - G * p).norm(), 1e-12) << p.transpose();
    EXPECT_NEAR(s.solid_fraction, 2e-7 / 1e-6, 1e-12);
  }
  // Far outside: no mortar.
  const MortarField::Sample out = f.sample(Vec3(1, 1, 1));
  EXPECT_EQ(out.solid_fraction, 0.0);
  EXPECT_EQ(out.velocity_m_per_s, Vec3::Zero());
}

TEST(MortarDrag, BackwardEulerTranslationMatchesItsClosedForm) {
  // Uniform mortar velocity, samples on a line through the centre of mass: the rotation
  // decouples and v' = (m v + h C u)/(m + h C) exactly.
  const Vec3 u(0.2, -0.1, 0.05);
  std::vector<Vec3> r = {Vec3(-0.03, 0, 0), Vec3(0, 0, 0), Vec3(0.03, 0, 0)};
  std::vector<double> c = {1.0, 1.0, 1.0};
  std::vector<Vec3> us(3, u);
  const double m = 2e-4, h = 3e-5;
  const Mat3 J = Vec3(1e-12, 6e-8, 6e-8).asDiagonal();
  const RigidVelocity now{Vec3(0, 0, -1), Vec3::Zero()};
  const RigidVelocity next = implicit_drag_step(now, m, J, r, c, us, h);
  const Vec3 expect = (m * now.v + h * 3.0 * u) / (m + h * 3.0);
  EXPECT_LT((next.v - expect).norm(), 1e-12);
  EXPECT_LT(next.w.norm(), 1e-9);
  // The slender-body coefficient (Batchelor 1970): 4 pi mu / (ln 2 kappa + 0.5).
  EXPECT_NEAR(slender_body_drag_per_length(120.0, 80.0), 4 * kPi * 120.0 / (std::log(160.0) + 0.5), 1e-12);
}

// Elements of radius 5 mm on a 20 mm lattice (no contacts with each other, none with a fibre
// lying between the rows), moving with velocity u(x) and no gravity unless given.
struct Lattice {
  int nx = 9, ny = 3, nz = 9;
  double spacing_m = 0.02;
};

std::unique_ptr<World> world_with_lattice(const Lattice& lat, double viscosity_Pa_s, const Vec3& gravity,
                                          const std::function<Vec3(const Vec3&)>& u) {
  WorldConfig cfg;
  cfg.gravity_m_per_s2 = gravity;
  cfg.sfrscc.mortar_drag.viscosity_Pa_s = viscosity_Pa_s;
  cfg.sfrscc.mortar_drag.cell_m = lat.spacing_m;
  cfg.sfrscc.mortar_drag.full_solid_fraction = 0.01;  // the sparse lattice stands for full concrete
  auto w = std::make_unique<World>(cfg);
  w->set_fibre_geometry(FibreGeometry::build(FibreShape{}));
  for (int i = 0; i < lat.nx; ++i)
    for (int j = 0; j < lat.ny; ++j)
      for (int k = 0; k < lat.nz; ++k) {
        const Vec3 x(lat.spacing_m * (i - lat.nx / 2), lat.spacing_m * (j - lat.ny / 2), lat.spacing_m * (k - lat.nz / 2));
        w->add_element(x, 4e-3, 5e-3, 1e-3, u(x));
      }
  return w;
}

TEST(MortarDrag, FibreSinksAtTheSlenderBodyTerminalSpeed) {
  // Resting concrete, gravity on the fibre only (the lattice is held): m g = C v_t, with
  // C = xi L the whole wire's transverse coefficient (every sample fully in the mortar).
  const double mu = 1.0;
  auto w = world_with_lattice(Lattice{}, mu, Vec3(0, 0, -9.81), [](const Vec3&) { return Vec3::Zero(); });
  for (uint32_t e = 0; e < w->elements().size(); ++e) w->set_element_fixed(e, true);
  w->add_fibre(Vec3(0.0, 0.01, 0.01), Quat::Identity());  // shaft along x, between the rows
  w->set_time_step(2e-5);
  w->step(1000);  // 20 ms: 13 relaxation times m/C
  const FibreGeometry& g = w->fibre_geometry();
  const double C = slender_body_drag_per_length(mu, g.developed_length_m / (2 * g.sphere_radius_m)) * g.developed_length_m;
  const double v_t = g.mass_kg * 9.81 / C;
  EXPECT_NEAR(w->fibres().velocity_m_per_s[0].z(), -v_t, 1e-3 * v_t);
  EXPECT_LT(w->fibres().velocity_m_per_s[0].head<2>().norm(), 1e-6 * v_t);
  // A fibre out of the concrete falls freely: no mortar in the air.
  auto air = world_with_lattice(Lattice{}, mu, Vec3(0, 0, -9.81), [](const Vec3&) { return Vec3::Zero(); });
  for (uint32_t e = 0; e < air->elements().size(); ++e) air->set_element_fixed(e, true);
  air->add_fibre(Vec3(0.0, 0.01, 1.0), Quat::Identity());
  air->set_time_step(2e-5);
  air->step(1000);
  EXPECT_NEAR(air->fibres().velocity_m_per_s[0].z(), -9.81 * 0.02, 1e-9);
}

TEST(MortarDrag, UniformFlowCarriesTheFibre) {
  const Vec3 U(0.15, 0.0, -0.05);
  auto w = world_with_lattice(Lattice{}, 10.0, Vec3::Zero(), [&](const Vec3&) { return U; });
  w->add_fibre(Vec3(0.0, 0.01, 0.01), Quat(Eigen::AngleAxisd(0.4, Vec3::UnitY())));
  w->set_time_step(2e-5);
  w->step(200);
  EXPECT_LT((w->fibres().velocity_m_per_s[0] - U).norm(), 1e-6 * U.norm());
  EXPECT_LT(w->fibres().angular_momentum_N_m_s[0].norm(), 1e-15);  // a uniform flow does not turn it
}

TEST(MortarDrag, RodInSimpleShearRotatesAsJeffery) {
  // u = gamma_dot z e_x. A rod (infinite aspect ratio) in the x-z plane at angle phi from x:
  // d phi/dt = -gamma_dot sin^2 phi, so cot phi = cot phi0 + gamma_dot t. From vertical
  // (phi0 = 90 deg), gamma_dot t = 1 gives 45 deg and gamma_dot t = 2 gives 26.57 deg.
  const double gamma_dot = 5.0;
  auto w = world_with_lattice(Lattice{}, 10.0, Vec3::Zero(), [&](const Vec3& x) { return Vec3(gamma_dot * x.z(), 0, 0); });
  // Shaft (body x) along z; the hooks bend in the body x-y plane, put along world y.
  const Quat q0 = Quat(Eigen::AngleAxisd(-kPi / 2, Vec3::UnitY()));
  w->add_fibre(Vec3(0.0, 0.01, 0.0), q0);
  ASSERT_NEAR(w->fibre_direction(0).z(), 1.0, 1e-12);
  const double dt = 2e-5;
  w->set_time_step(dt);
  for (double gt : {1.0, 2.0}) {
    const int steps = int(std::lround(gt / gamma_dot / dt)) - int(w->step_count());
    w->step(steps);
    const Vec3 p = w->fibre_direction(0);
    const double phi = std::atan2(std::abs(p.z()), std::abs(p.x()));
    EXPECT_NEAR(phi, std::atan(1.0 / gt), 0.5 * kPi / 180) << "gamma_dot t = " << gt;
    EXPECT_LT(std::abs(p.y()), 1e-3);  // stays in the shear plane
    EXPECT_GT(p.x() * p.z(), 0);       // tipped downstream at the top
  }
}

TEST(MortarDrag, NonFiniteElementStopsWithTheDiagnosticNotACrash) {
  auto w = world_with_lattice(Lattice{}, 10.0, Vec3::Zero(), [](const Vec3&) { return Vec3::Zero(); });
  w->add_fibre(Vec3(0.0, 0.01, 0.01), Quat::Identity());
  w->set_time_step(2e-5);
  w->step(2);
  w->elements().velocity_m_per_s[7] = Vec3(std::nan(""), 0, 0);
  EXPECT_THROW(w->step(1), NumericalError);
}

}  // namespace
}  // namespace sfrscc::core
