// Perspective camera of the fibre view.
#include "render/camera.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace sfrscc::render {
namespace {

TEST(Camera, CentreProjectsToTheImageCentreAndTheBoxFits) {
  const analysis::Box box;
  const Camera camera = Camera::looking_at_box(box, 800, 600, -55.0, 25.0, 30.0);
  const Eigen::Vector3d centre = camera.project(box.centre_m());
  EXPECT_NEAR(centre.x(), 400.0, 1e-9);
  EXPECT_NEAR(centre.y(), 300.0, 1e-9);
  for (int bits = 0; bits < 8; ++bits) {
    const Eigen::Vector3d corner((bits & 1) ? 0.15 : 0.0, (bits & 2) ? 0.15 : 0.0, (bits & 4) ? 0.15 : 0.0);
    const Eigen::Vector3d px = camera.project(corner);
    EXPECT_GT(px.x(), 0.0);
    EXPECT_LT(px.x(), 800.0);
    EXPECT_GT(px.y(), 0.0);
    EXPECT_LT(px.y(), 600.0);
    EXPECT_GT(px.z(), -1.0);
    EXPECT_LT(px.z(), 1.0);
  }
  // z is up on the screen; the corner nearest the eye (x max, y min) is in front.
  EXPECT_LT(camera.project({0.075, 0.075, 0.15}).y(), camera.project({0.075, 0.075, 0.0}).y());
  EXPECT_LT(camera.project({0.15, 0.0, 0.075}).z(), camera.project({0.0, 0.15, 0.075}).z());
}

TEST(Camera, PixelsPerMetreMatchesTheProjection) {
  const Camera camera = Camera::looking_at_box(analysis::Box{}, 1024, 1024, 30.0, 40.0, 35.0);
  const Eigen::Vector3d point(0.05, 0.1, 0.02);
  const Eigen::Vector3d right = camera.forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  const double step_m = 1e-4;
  const double measured_px =
      (camera.project(point + step_m * right) - camera.project(point)).head<2>().norm();
  EXPECT_NEAR(measured_px / step_m, camera.pixels_per_m_at(point), 1e-3 * camera.pixels_per_m_at(point));
}

}  // namespace
}  // namespace sfrscc::render
