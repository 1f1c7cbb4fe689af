// Region grid: assignment at edges, bounds, centroid and length-weighted fields.
#include "analysis/regions.h"

#include <cmath>

#include <gtest/gtest.h>

#include "random_fibres.h"

namespace sfrscc::analysis {
namespace {

using testing::fibres_at;
using testing::Random;

const Box kMould;        // [0, 0.15]³
const RegionGrid kGrid;  // 3×3×3, planes every 50 mm

TEST(Regions, CellsAreHalfOpenAndClampedIntoTheBox) {
  using Cell = std::array<int, 3>;
  EXPECT_EQ(region_cell(kMould, kGrid, {0.0, 0.0, 0.0}), (Cell{0, 0, 0}));
  // On the nominal planes 50 and 100 mm (0.15·k/3 rounds just below the literals), and below.
  EXPECT_EQ(region_cell(kMould, kGrid, {0.05, 0.10, 0.0499999}), (Cell{1, 2, 0}));
  // Exactly on an interior plane: the cell above it; one ulp below: the cell below.
  const double plane_m = grid_plane_m(kMould, kGrid, 0, 2);
  EXPECT_EQ(region_cell(kMould, kGrid, {plane_m, 0.0, 0.0})[0], 2);
  EXPECT_EQ(region_cell(kMould, kGrid, {std::nextafter(plane_m, 0.0), 0.0, 0.0})[0], 1);
  // The max face belongs to the last cell; outside points are clamped.
  EXPECT_EQ(region_cell(kMould, kGrid, {0.15, 0.15, 0.15}), (Cell{2, 2, 2}));
  EXPECT_EQ(region_cell(kMould, kGrid, {-0.01, 0.2, 0.07}), (Cell{0, 2, 1}));
}

TEST(Regions, BoundsTileTheBoxAndAgreeWithAssignment) {
  const Box box{{-0.1, 0.0, 0.3}, {0.2, 0.07, 0.31}};
  const RegionGrid grid{7, 3, 5};
  double volume_m3 = 0.0;
  for (int index = 0; index < grid.count(); ++index) {
    const std::array<int, 3> cell = grid.cell(index);
    EXPECT_EQ(grid.index(cell), index);
    const Box bounds = region_bounds(box, grid, cell);
    volume_m3 += bounds.size_m().prod();
    EXPECT_EQ(region_cell(box, grid, bounds.min_m), cell);  // the min corner is inside
    if (cell[0] + 1 < grid.nx) {
      EXPECT_EQ(region_cell(box, grid, {bounds.max_m.x(), bounds.min_m.y(), bounds.min_m.z()})[0],
                cell[0] + 1);
    }
  }
  EXPECT_NEAR(volume_m3, box.size_m().prod(), 1e-15);
  EXPECT_EQ(grid_plane_m(box, grid, 0, 7), 0.2);
}

TEST(Regions, CentroidWeightingCountsEachFibreOnce) {
  FibreSet fibres = fibres_at({{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}});
  fibres.centroid_m = {{0.01, 0.01, 0.01}, {0.05, 0.01, 0.01}, {0.149, 0.149, 0.149}, {0.07, 0.07, 0.07}};
  const OrientationField field = orientation_field(fibres, kMould);
  EXPECT_EQ(field.regions.size(), 27u);
  EXPECT_EQ(field.at(0, 0, 0).stats.fibre_count, 1u);
  EXPECT_EQ(field.at(0, 0, 0).stats.eta, Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(field.at(1, 0, 0).stats.eta, Eigen::Vector3d(0, 1, 0));  // on the plane x = 50 mm
  EXPECT_EQ(field.at(2, 2, 2).stats.eta, Eigen::Vector3d(0, 0, 1));
  EXPECT_NEAR(field.at(1, 1, 1).stats.tensor(0, 1), 0.5, 1e-15);
  EXPECT_EQ(field.at(2, 0, 0).stats.fibre_count, 0u);
  EXPECT_TRUE(field.at(1, 1, 1).bounds.min_m.isApprox(Eigen::Vector3d::Constant(0.05), 1e-12));
  std::size_t total = 0;
  for (const Region& region : field.regions) total += region.stats.fibre_count;
  EXPECT_EQ(total, 4u);
  EXPECT_THROW(field.at(3, 0, 0), std::out_of_range);
}

// A 60 mm shaft along x centred at x = 75 mm spans [45, 105] mm: 5 mm in the first cell, 50 mm
// in the middle one, 5 mm in the last.
TEST(Regions, ShaftSplitAcrossRegions) {
  const std::vector<RegionShare> shares =
      segment_shares(kMould, kGrid, {{0.045, 0.02, 0.02}, {0.105, 0.02, 0.02}});
  ASSERT_EQ(shares.size(), 3u);
  EXPECT_EQ(shares[0].region, kGrid.index({0, 0, 0}));
  EXPECT_NEAR(shares[0].fraction, 1.0 / 12.0, 1e-12);
  EXPECT_NEAR(shares[1].fraction, 10.0 / 12.0, 1e-12);
  EXPECT_NEAR(shares[2].fraction, 1.0 / 12.0, 1e-12);
  EXPECT_EQ(shares[2].region, kGrid.index({2, 0, 0}));
}

TEST(Regions, ShaftSplitEdgeCases) {
  // Zero length, on the plane y = 50 mm: the point's region, the one above the plane.
  std::vector<RegionShare> shares = segment_shares(kMould, kGrid, {{0.02, 0.05, 0.02}, {0.02, 0.05, 0.02}});
  ASSERT_EQ(shares.size(), 1u);
  EXPECT_EQ(shares[0].region, kGrid.index({0, 1, 0}));
  // Centred on a plane: half each side.
  shares = segment_shares(kMould, kGrid, {{0.02, 0.02, 0.02}, {0.02, 0.08, 0.02}});
  ASSERT_EQ(shares.size(), 2u);
  EXPECT_NEAR(shares[0].fraction, 0.5, 1e-12);
  // Partly outside the box: the outer part counts for the boundary region.
  shares = segment_shares(kMould, kGrid, {{-0.02, 0.02, 0.02}, {0.04, 0.02, 0.02}});
  ASSERT_EQ(shares.size(), 1u);
  EXPECT_DOUBLE_EQ(shares[0].fraction, 1.0);
  // A diagonal through a corner where three planes meet.
  shares = segment_shares(kMould, kGrid, {{0.03, 0.03, 0.03}, {0.07, 0.07, 0.07}});
  ASSERT_EQ(shares.size(), 2u);
  EXPECT_NEAR(shares[0].fraction + shares[1].fraction, 1.0, 1e-15);
  EXPECT_NEAR(shares[0].fraction, 0.5, 1e-12);
}

TEST(Regions, LengthWeightedFieldConservesFibres) {
  Random random(17);
  FibreSet fibres;
  const std::size_t n = 2000;
  for (std::size_t i = 0; i < n; ++i) {
    fibres.centroid_m.emplace_back(random.uniform(0.03, 0.12), random.uniform(0.03, 0.12),
                                   random.uniform(0.03, 0.12));
    fibres.direction.push_back(random.isotropic_direction());
  }
  const FieldOptions options{kGrid, RegionWeighting::kShaftLength};
  const OrientationField field = orientation_field(fibres, kMould, options);
  double weight = 0.0;
  std::size_t pieces = 0;
  for (const Region& region : field.regions) {
    weight += region.stats.weight;
    pieces += region.stats.fibre_count;
    EXPECT_NEAR(region.histogram.total_weight(), region.stats.weight, 1e-9);
  }
  EXPECT_NEAR(weight, static_cast<double>(n), 1e-9);
  EXPECT_GT(pieces, n);  // a 60 mm fibre in 50 mm cells nearly always crosses a plane

  // One fibre along x across three cells: the weights are the length fractions.
  FibreSet one = fibres_at({{1, 0, 0}}, {0.075, 0.02, 0.02});
  const OrientationField split = orientation_field(one, kMould, options);
  EXPECT_NEAR(split.at(0, 0, 0).stats.weight, 1.0 / 12.0, 1e-12);
  EXPECT_NEAR(split.at(1, 0, 0).stats.weight, 10.0 / 12.0, 1e-12);
  EXPECT_EQ(split.at(2, 0, 0).stats.eta, Eigen::Vector3d(1, 0, 0));
  // The tips come from the centreline when there is one (here a shorter, 20 mm fibre).
  one.centreline_m = {{{0.04, 0.02, 0.02}, {0.06, 0.02, 0.02}}};
  const OrientationField from_centreline = orientation_field(one, kMould, options);
  EXPECT_NEAR(from_centreline.at(0, 0, 0).stats.weight, 0.5, 1e-12);
  EXPECT_EQ(from_centreline.at(2, 0, 0).stats.fibre_count, 0u);
}

}  // namespace
}  // namespace sfrscc::analysis
