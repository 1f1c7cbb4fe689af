#include "ellipse.h"

#include <cmath>
#include <limits>

namespace sfrscc::analysis {

std::array<int, 2> plane_axes(ViewPlane plane) {
  return plane == ViewPlane::kTop ? std::array<int, 2>{0, 1} : std::array<int, 2>{0, 2};
}

int viewing_axis(ViewPlane plane) { return plane == ViewPlane::kTop ? 2 : 1; }

double Ellipse2d::aspect_ratio() const {
  return minor > 0.0 ? major / minor : std::numeric_limits<double>::infinity();
}

std::optional<Ellipse2d> plane_ellipse(const Eigen::Matrix3d& tensor, ViewPlane plane) {
  const auto [u, v] = plane_axes(plane);
  const double a = tensor(u, u);
  const double c = tensor(v, v);
  const double b = 0.5 * (tensor(u, v) + tensor(v, u));
  const double trace = a + c;
  if (!(trace > 1e-12)) return std::nullopt;
  // Closed form for a symmetric 2×2 block [[a, b], [b, c]]: λ = (a + c)/2 ± √(((a − c)/2)² + b²),
  // first eigenvector at ½·atan2(2b, a − c).
  const double half_gap = std::hypot(0.5 * (a - c), b) / trace;
  Ellipse2d ellipse;
  ellipse.major = 0.5 + half_gap;
  ellipse.minor = 0.5 - half_gap;
  ellipse.angle_rad = 0.5 * std::atan2(2.0 * b, a - c);
  return ellipse;
}

std::vector<ViewCell> view_cells(const OrientationField& field, ViewPlane plane) {
  const auto [u, v] = plane_axes(plane);
  const int w = viewing_axis(plane);
  const int nu = field.grid.cells_along(u);
  const int nv = field.grid.cells_along(v);
  std::vector<ViewCell> cells;
  cells.reserve(static_cast<std::size_t>(nu * nv));
  for (int j = 0; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      OrientationAccumulator column;
      std::array<int, 3> cell{};
      cell[static_cast<std::size_t>(u)] = i;
      cell[static_cast<std::size_t>(v)] = j;
      for (int k = 0; k < field.grid.cells_along(w); ++k) {
        cell[static_cast<std::size_t>(w)] = k;
        column.add(field.regions.at(static_cast<std::size_t>(field.grid.index(cell))).stats);
      }
      ViewCell view;
      view.cell = {i, j};
      view.min_m = {grid_plane_m(field.box, field.grid, u, i), grid_plane_m(field.box, field.grid, v, j)};
      view.max_m = {grid_plane_m(field.box, field.grid, u, i + 1),
                    grid_plane_m(field.box, field.grid, v, j + 1)};
      view.stats = column.stats();
      view.ellipse = plane_ellipse(view.stats.tensor, plane);
      cells.push_back(view);
    }
  }
  return cells;
}

}  // namespace sfrscc::analysis
