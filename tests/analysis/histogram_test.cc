// θ_i = acos|p·e_i| histograms against analytic distributions.
#include "analysis/histogram.h"

#include <cmath>
#include <numeric>

#include <gtest/gtest.h>

#include "analysis/angles.h"
#include "analysis/regions.h"
#include "random_fibres.h"

namespace sfrscc::analysis {
namespace {

using testing::fibres_at;
using testing::Random;

TEST(Histogram, AlignedFibresFillTheEndBins) {
  const AngleHistogram h = angle_histogram(fibres_at({{1, 0, 0}, {-1, 0, 0}}), 9);
  EXPECT_EQ(h.bins(), 9);
  EXPECT_DOUBLE_EQ(h.bin_width_deg(), 10.0);
  EXPECT_DOUBLE_EQ(h.fraction(0, 0), 1.0);  // θ_x = 0°
  EXPECT_DOUBLE_EQ(h.fraction(1, 8), 1.0);  // θ_y = 90° is in the last bin
  EXPECT_DOUBLE_EQ(h.fraction(2, 8), 1.0);
  EXPECT_DOUBLE_EQ(h.total_weight(), 2.0);
}

// Isotropic: cos θ uniform on [0, 1], so P(θ ∈ [θa, θb)) = cos θa − cos θb.
TEST(Histogram, IsotropicMatchesCosineLaw) {
  Random random(23);
  std::vector<Eigen::Vector3d> p(40000);
  for (Eigen::Vector3d& d : p) d = random.isotropic_direction();
  const AngleHistogram h = angle_histogram(fibres_at(p));
  for (int axis = 0; axis < 3; ++axis) {
    double sum = 0.0;
    for (int bin = 0; bin < h.bins(); ++bin) {
      const double expected = std::cos(rad_from_deg(h.bin_lower_deg(bin))) -
                              std::cos(rad_from_deg(h.bin_lower_deg(bin) + h.bin_width_deg()));
      EXPECT_NEAR(h.fraction(axis, bin), expected, 0.006) << "axis " << axis << " bin " << bin;
      sum += h.fraction(axis, bin);
    }
    EXPECT_NEAR(sum, 1.0, 1e-12);
  }
}

// Planar random in x–y: θ_x = acos|cos φ| is uniform on [0°, 90°]; θ_z = 90° always.
TEST(Histogram, PlanarRandomIsUniformInPlane) {
  Random random(29);
  std::vector<Eigen::Vector3d> p(36000);
  for (Eigen::Vector3d& d : p) d = random.planar_direction();
  const AngleHistogram h = angle_histogram(fibres_at(p), 6);
  for (int bin = 0; bin < 6; ++bin) {
    EXPECT_NEAR(h.fraction(0, bin), 1.0 / 6.0, 0.01);
    EXPECT_NEAR(h.fraction(1, bin), 1.0 / 6.0, 0.01);
  }
  EXPECT_DOUBLE_EQ(h.fraction(2, 5), 1.0);
}

TEST(Histogram, WeightsAndAngle) {
  AngleHistogram h(3);
  const Eigen::Vector3d at_45_deg(1, 0, 1);
  EXPECT_NEAR(AngleHistogram::angle_deg(at_45_deg, 0), 45.0, 1e-12);
  h.add(at_45_deg, 0.25);
  h.add({0, 0, 1}, 0.75);
  EXPECT_DOUBLE_EQ(h.weight(0, 1), 0.25);
  EXPECT_DOUBLE_EQ(h.weight(0, 2), 0.75);
  EXPECT_DOUBLE_EQ(h.fraction(2, 0), 0.75);
  EXPECT_THROW(AngleHistogram(0), std::invalid_argument);
  EXPECT_EQ(AngleHistogram(4).fraction(0, 0), 0.0);
}

TEST(Histogram, PerRegionFollowsTheField) {
  FibreSet fibres = fibres_at({{1, 0, 0}, {0, 0, 1}, {0, 0, 1}});
  fibres.centroid_m = {{0.01, 0.01, 0.01}, {0.14, 0.14, 0.14}, {0.13, 0.14, 0.14}};
  const OrientationField field =
      orientation_field(fibres, Box{}, {RegionGrid{}, RegionWeighting::kCentroid, 9});
  EXPECT_DOUBLE_EQ(field.at(0, 0, 0).histogram.fraction(0, 0), 1.0);
  EXPECT_DOUBLE_EQ(field.at(2, 2, 2).histogram.weight(2, 0), 2.0);
  EXPECT_DOUBLE_EQ(field.at(1, 1, 1).histogram.total_weight(), 0.0);
  EXPECT_EQ(field.at(1, 1, 1).histogram.bins(), 9);
}

}  // namespace
}  // namespace sfrscc::analysis
