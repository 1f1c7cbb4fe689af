#include "regions.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

namespace sfrscc::analysis {

void validate(const RegionGrid& grid) {
  if (grid.nx < 1 || grid.ny < 1 || grid.nz < 1) {
    throw std::invalid_argument("RegionGrid: every axis needs at least one cell");
  }
}

double grid_plane_m(const Box& box, const RegionGrid& grid, int axis, int k) {
  const int n = grid.cells_along(axis);
  if (k == n) return box.max_m(axis);  // exact, whatever the rounding of the quotient below
  return box.min_m(axis) + (box.max_m(axis) - box.min_m(axis)) * k / n;
}

Box region_bounds(const Box& box, const RegionGrid& grid, const std::array<int, 3>& cell) {
  Box bounds;
  for (int axis = 0; axis < 3; ++axis) {
    const int k = cell[static_cast<std::size_t>(axis)];
    bounds.min_m(axis) = grid_plane_m(box, grid, axis, k);
    bounds.max_m(axis) = grid_plane_m(box, grid, axis, k + 1);
  }
  return bounds;
}

std::array<int, 3> region_cell(const Box& box, const RegionGrid& grid, const Eigen::Vector3d& point_m) {
  std::array<int, 3> cell{};
  for (int axis = 0; axis < 3; ++axis) {
    const int n = grid.cells_along(axis);
    const double t = (point_m(axis) - box.min_m(axis)) / (box.max_m(axis) - box.min_m(axis)) * n;
    int k = std::clamp(static_cast<int>(std::floor(t)), 0, n - 1);
    // The floor may be off by one next to a plane; settle against the planes themselves.
    while (k > 0 && point_m(axis) < grid_plane_m(box, grid, axis, k)) --k;
    while (k < n - 1 && point_m(axis) >= grid_plane_m(box, grid, axis, k + 1)) ++k;
    cell[static_cast<std::size_t>(axis)] = k;
  }
  return cell;
}

std::vector<RegionShare> segment_shares(const Box& box, const RegionGrid& grid, const Segment& segment) {
  const Eigen::Vector3d d_m = segment.end_m - segment.start_m;
  if (d_m.squaredNorm() == 0.0) return {{grid.index(region_cell(box, grid, segment.start_m)), 1.0}};
  std::vector<double> breaks{0.0, 1.0};  // segment parameter t ∈ [0, 1]
  for (int axis = 0; axis < 3; ++axis) {
    if (d_m(axis) == 0.0) continue;
    for (int k = 1; k < grid.cells_along(axis); ++k) {
      const double t = (grid_plane_m(box, grid, axis, k) - segment.start_m(axis)) / d_m(axis);
      if (t > 0.0 && t < 1.0) breaks.push_back(t);
    }
  }
  std::sort(breaks.begin(), breaks.end());
  std::map<int, double> fraction_by_region;
  for (std::size_t j = 0; j + 1 < breaks.size(); ++j) {
    const double span = breaks[j + 1] - breaks[j];
    if (span <= 0.0) continue;
    // Cells are convex, so the midpoint of a piece between consecutive planes names its cell.
    const Eigen::Vector3d mid_m = segment.start_m + 0.5 * (breaks[j] + breaks[j + 1]) * d_m;
    fraction_by_region[grid.index(region_cell(box, grid, mid_m))] += span;
  }
  std::vector<RegionShare> shares;
  for (const auto& [region, fraction] : fraction_by_region) shares.push_back({region, fraction});
  return shares;
}

const Region& OrientationField::at(int ix, int iy, int iz) const {
  if (ix < 0 || ix >= grid.nx || iy < 0 || iy >= grid.ny || iz < 0 || iz >= grid.nz) {
    throw std::out_of_range("OrientationField::at: cell (" + std::to_string(ix) + ", " + std::to_string(iy) +
                            ", " + std::to_string(iz) + ") outside the grid");
  }
  return regions.at(static_cast<std::size_t>(grid.index({ix, iy, iz})));
}

OrientationField orientation_field(const FibreSet& fibres, const Box& box, const FieldOptions& options) {
  validate(fibres);
  validate(box);
  validate(options.grid);
  const RegionGrid& grid = options.grid;
  std::vector<OrientationAccumulator> accumulators(static_cast<std::size_t>(grid.count()));
  std::vector<AngleHistogram> histograms(static_cast<std::size_t>(grid.count()),
                                         AngleHistogram(options.histogram_bins));
  for (std::size_t i = 0; i < fibres.size(); ++i) {
    const Eigen::Vector3d& p = fibres.direction[i];
    if (options.weighting == RegionWeighting::kCentroid) {
      const auto region = static_cast<std::size_t>(grid.index(region_cell(box, grid, fibres.centroid_m[i])));
      accumulators[region].add(p);
      histograms[region].add(p);
    } else {
      for (const RegionShare& share : segment_shares(box, grid, shaft_segment(fibres, i))) {
        accumulators[static_cast<std::size_t>(share.region)].add(p, share.fraction);
        histograms[static_cast<std::size_t>(share.region)].add(p, share.fraction);
      }
    }
  }
  OrientationField field;
  field.box = box;
  field.grid = grid;
  field.weighting = options.weighting;
  field.regions.reserve(static_cast<std::size_t>(grid.count()));
  for (int index = 0; index < grid.count(); ++index) {
    const std::array<int, 3> cell = grid.cell(index);
    field.regions.push_back({cell, region_bounds(box, grid, cell),
                             accumulators[static_cast<std::size_t>(index)].stats(),
                             histograms[static_cast<std::size_t>(index)]});
  }
  return field;
}

}  // namespace sfrscc::analysis
