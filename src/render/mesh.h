// Triangle meshes in pixel space, and thick lines made of triangles.
//
// Lines are drawn as triangles rather than GL wide lines: wide lines do not exist in a core
// profile, and GL_LINE_SMOOTH leaves beads at the joints of line strips (toolchain.md). The 4×
// multisampled framebuffer antialiases the triangle edges.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace sfrscc::render {

struct Colour {
  float r = 0.0f, g = 0.0f, b = 0.0f, a = 1.0f;
};

// Pixel coordinates: origin at the top-left corner of the image, y down. depth: normalised
// device depth in [−1, 1] (near to far), used only with the depth test.
struct Vertex {
  float x_px = 0.0f, y_px = 0.0f, depth = 0.0f;
  float r = 0.0f, g = 0.0f, b = 0.0f, a = 1.0f;
};

struct Mesh {
  std::vector<Vertex> vertices;
  std::vector<std::uint32_t> indices;  // triangles
};

struct StrokePoint {
  Eigen::Vector2d px = Eigen::Vector2d::Zero();
  double depth = 0.0;
  double half_width_px = 1.0;
};

// Appends a thick polyline: miter joins (the miter is capped at twice the half width, for
// sharp turns), flat ends. Across the width the colour goes from `edge` to `centre` and back,
// which shades a 3D fibre like a lit tube; give the same colour twice for a flat line.
// Points closer than 1e-6 px to their predecessor are dropped; fewer than two left, nothing.
void add_stroke(Mesh& mesh, const std::vector<StrokePoint>& points, bool closed, const Colour& centre,
                const Colour& edge);
// Flat 2D line of constant width at depth 0.
void add_line(Mesh& mesh, const std::vector<Eigen::Vector2d>& points_px, double width_px,
              const Colour& colour, bool closed = false);

// Cuts a polyline into dashes of length dash_px separated by gaps of gap_px, measured along it.
// For a closed curve the period is stretched so that a whole, even number of periods fits:
// a centrally symmetric closed curve (an ellipse) then gets a dash pattern with the same
// symmetry, and no half dash where the curve closes.
std::vector<std::vector<Eigen::Vector2d>> dash_polyline(const std::vector<Eigen::Vector2d>& points_px,
                                                        bool closed, double dash_px, double gap_px);

// `segments` points (not repeated at the end) of centre + a·cos t·major + b·sin t·minor, t from 0.
std::vector<Eigen::Vector2d> ellipse_points(const Eigen::Vector2d& centre_px,
                                            const Eigen::Vector2d& major_axis_px,
                                            const Eigen::Vector2d& minor_axis_px, double semi_major_px,
                                            double semi_minor_px, int segments);

}  // namespace sfrscc::render
