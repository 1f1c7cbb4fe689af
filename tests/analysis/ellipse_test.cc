// Fig. 7 ellipses from orientation tensors.
#include "analysis/ellipse.h"

#include <cmath>

#include <gtest/gtest.h>

#include "analysis/angles.h"
#include "random_fibres.h"

namespace sfrscc::analysis {
namespace {

using testing::fibres_at;

Eigen::Matrix3d in_plane_tensor(double angle_deg, double major, double minor, int u, int v) {
  Eigen::Vector3d e1 = Eigen::Vector3d::Zero(), e2 = Eigen::Vector3d::Zero();
  const double c = std::cos(rad_from_deg(angle_deg)), s = std::sin(rad_from_deg(angle_deg));
  e1(u) = c;
  e1(v) = s;
  e2(u) = -s;
  e2(v) = c;
  return major * e1 * e1.transpose() + minor * e2 * e2.transpose();
}

TEST(Ellipse, TopViewAngleAndEigenvalues) {
  const std::optional<Ellipse2d> e = plane_ellipse(in_plane_tensor(30.0, 0.8, 0.2, 0, 1), ViewPlane::kTop);
  ASSERT_TRUE(e);
  EXPECT_NEAR(deg_from_rad(e->angle_rad), 30.0, 1e-12);
  EXPECT_NEAR(e->major, 0.8, 1e-12);
  EXPECT_NEAR(e->minor, 0.2, 1e-12);
  EXPECT_NEAR(e->aspect_ratio(), 4.0, 1e-10);
  EXPECT_TRUE(e->major_axis().isApprox(Eigen::Vector2d(std::cos(kPi / 6), std::sin(kPi / 6))));
}

TEST(Ellipse, NormalisedByTheInPlaneTrace) {
  // a = diag(0.5, 0.3, 0.2): top block diag(0.5, 0.3) → (0.625, 0.375) along x;
  // side block diag(0.5, 0.2) → (5/7, 2/7) along x.
  const Eigen::Matrix3d a = Eigen::Vector3d(0.5, 0.3, 0.2).asDiagonal();
  const Ellipse2d top = plane_ellipse(a, ViewPlane::kTop).value();
  EXPECT_NEAR(top.major, 0.625, 1e-12);
  EXPECT_NEAR(top.angle_rad, 0.0, 1e-12);
  const Ellipse2d side = plane_ellipse(a, ViewPlane::kSide).value();
  EXPECT_NEAR(side.major, 5.0 / 7.0, 1e-12);
  // Mostly vertical in the side view: the major axis points along z (v), at +90°.
  const Ellipse2d vertical =
      plane_ellipse(Eigen::Vector3d(0.2, 0.3, 0.5).asDiagonal(), ViewPlane::kSide).value();
  EXPECT_NEAR(vertical.angle_rad, kPi / 2, 1e-12);
  // Side view of a tilted x–z tensor: −20° from x towards z.
  const Ellipse2d tilted = plane_ellipse(in_plane_tensor(-20.0, 0.7, 0.3, 0, 2), ViewPlane::kSide).value();
  EXPECT_NEAR(deg_from_rad(tilted.angle_rad), -20.0, 1e-12);
}

TEST(Ellipse, RandomInPlaneIsACircleAndNormalFibresGiveNone) {
  const Ellipse2d circle = plane_ellipse(Eigen::Matrix3d::Identity() / 3.0, ViewPlane::kTop).value();
  EXPECT_DOUBLE_EQ(circle.major, 0.5);
  EXPECT_DOUBLE_EQ(circle.aspect_ratio(), 1.0);
  Eigen::Matrix3d along_z = Eigen::Matrix3d::Zero();
  along_z(2, 2) = 1.0;
  EXPECT_FALSE(plane_ellipse(along_z, ViewPlane::kTop));
  EXPECT_FALSE(plane_ellipse(Eigen::Matrix3d::Zero(), ViewPlane::kSide));
  // All fibres along x: a line (λ2 = 0).
  EXPECT_TRUE(
      std::isinf(plane_ellipse(Eigen::Vector3d(1, 0, 0).asDiagonal(), ViewPlane::kTop)->aspect_ratio()));
}

// The top view merges each column of regions along z, weighted by fibre count.
TEST(Ellipse, ViewCellsMergeColumns) {
  FibreSet fibres = fibres_at({{1, 0, 0}, {1, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}});
  fibres.centroid_m = {
      {0.01, 0.01, 0.01}, {0.01, 0.01, 0.01}, {0.01, 0.01, 0.07}, {0.01, 0.01, 0.14}, {0.14, 0.14, 0.14}};
  const OrientationField field = orientation_field(fibres, Box{});
  const std::vector<ViewCell> top = view_cells(field, ViewPlane::kTop);
  ASSERT_EQ(top.size(), 9u);
  EXPECT_EQ(top[0].stats.fibre_count, 4u);
  EXPECT_NEAR(top[0].stats.tensor(0, 0), 0.75, 1e-12);
  EXPECT_NEAR(top[0].ellipse->major, 0.75, 1e-12);
  EXPECT_FALSE(top[8].ellipse);  // only a vertical fibre there
  EXPECT_FALSE(top[4].ellipse);  // empty
  EXPECT_EQ(top[5].cell, (std::array<int, 2>{2, 1}));
  EXPECT_NEAR(top[5].min_m.x(), 0.10, 1e-12);
  EXPECT_NEAR(top[5].max_m.y(), 0.10, 1e-12);
  const std::vector<ViewCell> side = view_cells(field, ViewPlane::kSide);
  EXPECT_EQ(side[0].stats.fibre_count, 2u);         // the two x fibres at the bottom left
  EXPECT_NEAR(side[8].ellipse->major, 1.0, 1e-12);  // top right: one vertical fibre
  EXPECT_NEAR(side[8].ellipse->angle_rad, kPi / 2, 1e-12);
}

}  // namespace
}  // namespace sfrscc::analysis
