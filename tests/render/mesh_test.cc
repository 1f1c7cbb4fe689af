// Thick lines and dash patterns.
#include "render/mesh.h"

#include <cmath>

#include <gtest/gtest.h>

#include "analysis/angles.h"

namespace sfrscc::render {
namespace {

double polyline_length(const std::vector<Eigen::Vector2d>& points) {
  double length = 0.0;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) length += (points[i + 1] - points[i]).norm();
  return length;
}

TEST(Mesh, StrokeHasThreeVerticesPerPointAndFourTrianglesPerSegment) {
  Mesh mesh;
  add_line(mesh, {{0, 0}, {10, 0}, {10, 10}}, 4.0, {1, 0, 0, 1});
  EXPECT_EQ(mesh.vertices.size(), 9u);
  EXPECT_EQ(mesh.indices.size(), 2u * 12u);
  // The first point's offsets are ±2 px across the first segment.
  EXPECT_FLOAT_EQ(mesh.vertices[0].y_px, 2.0f);
  EXPECT_FLOAT_EQ(mesh.vertices[2].y_px, -2.0f);
  // The 90° corner gets a miter: offset 2·√2 along the bisector.
  EXPECT_NEAR(std::hypot(mesh.vertices[3].x_px - 10.0f, mesh.vertices[3].y_px), 2.0 * std::sqrt(2.0), 1e-5);
  add_line(mesh, {{0, 0}, {0, 1e-9}}, 4.0, {1, 0, 0, 1});  // degenerate: nothing
  EXPECT_EQ(mesh.vertices.size(), 9u);
  Mesh closed;
  add_line(closed, {{0, 0}, {10, 0}, {10, 10}, {0, 10}}, 2.0, {0, 0, 0, 1}, true);
  EXPECT_EQ(closed.indices.size(), 4u * 12u);
}

TEST(Mesh, DashesOfAnOpenLine) {
  const auto dashes = dash_polyline({{0, 0}, {50, 0}, {100, 0}}, false, 10.0, 5.0);
  ASSERT_EQ(dashes.size(), 7u);  // starts at 0, 15, …, 90; the last is cut at 100
  EXPECT_NEAR(polyline_length(dashes[0]), 10.0, 1e-12);
  EXPECT_NEAR(dashes[3].front().x(), 45.0, 1e-12);
  EXPECT_NEAR(polyline_length(dashes[3]), 10.0, 1e-12);  // across the vertex at 50
  EXPECT_NEAR(polyline_length(dashes[6]), 10.0, 1e-12);
}

// On a closed ellipse, a whole even number of periods: the pattern is symmetric under a half
// turn, and the dashes cover dash/(dash + gap) of the perimeter.
TEST(Mesh, DashesOfAnEllipseAreCentrallySymmetric) {
  const std::vector<Eigen::Vector2d> ellipse = ellipse_points({100, 100}, {1, 0}, {0, 1}, 80.0, 20.0, 192);
  const auto dashes = dash_polyline(ellipse, true, 12.0, 7.0);
  ASSERT_EQ(dashes.size() % 2, 0u);
  std::vector<Eigen::Vector2d> closed = ellipse;
  closed.push_back(ellipse.front());
  double covered = 0.0;
  for (const auto& dash : dashes) covered += polyline_length(dash);
  EXPECT_NEAR(covered / polyline_length(closed), 12.0 / 19.0, 1e-9);
  const std::size_t half = dashes.size() / 2;
  for (std::size_t k = 0; k < half; ++k) {
    const Eigen::Vector2d mirrored = Eigen::Vector2d(200, 200) - dashes[k].front();
    EXPECT_LT((dashes[k + half].front() - mirrored).norm(), 1e-6);
  }
}

TEST(Mesh, EllipsePoints) {
  const double c = std::cos(analysis::kPi / 6), s = std::sin(analysis::kPi / 6);
  const auto points = ellipse_points({5, 5}, {c, s}, {-s, c}, 4.0, 1.0, 4);
  ASSERT_EQ(points.size(), 4u);
  EXPECT_TRUE(points[0].isApprox(Eigen::Vector2d(5 + 4 * c, 5 + 4 * s)));
  EXPECT_TRUE(points[1].isApprox(Eigen::Vector2d(5 - s, 5 + c)));
}

}  // namespace
}  // namespace sfrscc::render
