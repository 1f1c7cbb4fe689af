#include "mesh.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "analysis/angles.h"

namespace sfrscc::render {
namespace {

Eigen::Vector2d perpendicular(const Eigen::Vector2d& d) { return {-d.y(), d.x()}; }

void push_vertex(Mesh& mesh, const Eigen::Vector2d& px, double depth, const Colour& c) {
  mesh.vertices.push_back({static_cast<float>(px.x()), static_cast<float>(px.y()), static_cast<float>(depth),
                           c.r, c.g, c.b, c.a});
}

}  // namespace

void add_stroke(Mesh& mesh, const std::vector<StrokePoint>& input, bool closed, const Colour& centre,
                const Colour& edge) {
  std::vector<StrokePoint> points;
  points.reserve(input.size());
  for (const StrokePoint& p : input) {
    if (points.empty() || (p.px - points.back().px).norm() > 1e-6) points.push_back(p);
  }
  if (closed && points.size() > 2 && (points.front().px - points.back().px).norm() <= 1e-6) points.pop_back();
  const std::size_t n = points.size();
  if (n < 2) return;
  closed = closed && n > 2;

  const auto first = static_cast<std::uint32_t>(mesh.vertices.size());
  for (std::size_t i = 0; i < n; ++i) {
    const bool has_prev = closed || i > 0;
    const bool has_next = closed || i + 1 < n;
    const StrokePoint& p = points[i];
    const Eigen::Vector2d d_prev =
        has_prev ? (p.px - points[(i + n - 1) % n].px).normalized() : Eigen::Vector2d::Zero();
    const Eigen::Vector2d d_next =
        has_next ? (points[(i + 1) % n].px - p.px).normalized() : Eigen::Vector2d::Zero();
    const Eigen::Vector2d n_prev = perpendicular(has_prev ? d_prev : d_next);
    const Eigen::Vector2d n_next = perpendicular(has_next ? d_next : d_prev);
    Eigen::Vector2d miter = n_prev + n_next;
    double scale = 1.0;
    if (miter.norm() < 1e-9) {
      miter = n_prev;  // a full reversal: no join to speak of
    } else {
      miter.normalize();
      scale = 1.0 / std::max(miter.dot(n_prev), 0.5);  // cap the miter at twice the half width
    }
    const Eigen::Vector2d offset = miter * (p.half_width_px * scale);
    push_vertex(mesh, p.px + offset, p.depth, edge);
    push_vertex(mesh, p.px, p.depth, centre);
    push_vertex(mesh, p.px - offset, p.depth, edge);
  }
  const std::size_t segments = closed ? n : n - 1;
  for (std::size_t i = 0; i < segments; ++i) {
    const std::uint32_t a = first + static_cast<std::uint32_t>(3 * i);
    const std::uint32_t b = first + static_cast<std::uint32_t>(3 * ((i + 1) % n));
    // Two quads per segment: left half (a, a+1, b+1, b) and right half (a+1, a+2, b+2, b+1).
    for (const std::uint32_t index :
         {a, a + 1, b + 1, a, b + 1, b, a + 1, a + 2, b + 2, a + 1, b + 2, b + 1}) {
      mesh.indices.push_back(index);
    }
  }
}

void add_line(Mesh& mesh, const std::vector<Eigen::Vector2d>& points_px, double width_px,
              const Colour& colour, bool closed) {
  std::vector<StrokePoint> points;
  points.reserve(points_px.size());
  for (const Eigen::Vector2d& p : points_px) points.push_back({p, 0.0, 0.5 * width_px});
  add_stroke(mesh, points, closed, colour, colour);
}

std::vector<std::vector<Eigen::Vector2d>> dash_polyline(const std::vector<Eigen::Vector2d>& points_px,
                                                        bool closed, double dash_px, double gap_px) {
  if (!(dash_px > 0.0) || !(gap_px >= 0.0)) throw std::invalid_argument("dash_polyline: bad dash pattern");
  std::vector<Eigen::Vector2d> path = points_px;
  if (closed && !path.empty()) path.push_back(path.front());
  if (path.size() < 2) return {};
  std::vector<double> arc_px(path.size(), 0.0);  // arc length at each point
  for (std::size_t i = 1; i < path.size(); ++i) arc_px[i] = arc_px[i - 1] + (path[i] - path[i - 1]).norm();
  const double length_px = arc_px.back();
  if (length_px == 0.0) return {};
  // Whole periods for a closed curve (stretched to fit), else as many as start on the line.
  int periods = static_cast<int>(std::ceil(length_px / (dash_px + gap_px) - 1e-9));
  if (closed) {
    periods = std::max(2, 2 * static_cast<int>(std::lround(length_px / (dash_px + gap_px) / 2.0)));
    const double stretch = length_px / (periods * (dash_px + gap_px));
    dash_px *= stretch;
    gap_px *= stretch;
  }
  const auto point_at = [&](double s_px) {
    const std::size_t i = std::min<std::size_t>(
        static_cast<std::size_t>(std::upper_bound(arc_px.begin(), arc_px.end(), s_px) - arc_px.begin()),
        path.size() - 1);
    const double span_px = arc_px[i] - arc_px[i - 1];
    const double t = span_px > 0.0 ? (s_px - arc_px[i - 1]) / span_px : 0.0;
    return Eigen::Vector2d(path[i - 1] + t * (path[i] - path[i - 1]));
  };
  std::vector<std::vector<Eigen::Vector2d>> dashes;
  for (int k = 0; k < periods; ++k) {
    const double start_px = k * (dash_px + gap_px);
    const double end_px = std::min(start_px + dash_px, length_px);
    std::vector<Eigen::Vector2d> dash{point_at(start_px)};
    for (std::size_t i = 0; i < path.size(); ++i) {
      if (arc_px[i] > start_px && arc_px[i] < end_px) dash.push_back(path[i]);
    }
    dash.push_back(point_at(end_px));
    dashes.push_back(std::move(dash));
  }
  return dashes;
}

std::vector<Eigen::Vector2d> ellipse_points(const Eigen::Vector2d& centre_px,
                                            const Eigen::Vector2d& major_axis_px,
                                            const Eigen::Vector2d& minor_axis_px, double semi_major_px,
                                            double semi_minor_px, int segments) {
  std::vector<Eigen::Vector2d> points;
  points.reserve(static_cast<std::size_t>(segments));
  for (int k = 0; k < segments; ++k) {
    const double t = 2.0 * analysis::kPi * k / segments;
    points.push_back(centre_px + semi_major_px * std::cos(t) * major_axis_px +
                     semi_minor_px * std::sin(t) * minor_axis_px);
  }
  return points;
}

}  // namespace sfrscc::render
