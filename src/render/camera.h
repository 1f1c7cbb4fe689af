// Perspective camera for the 3D fibre view.
#pragma once

#include <Eigen/Core>

#include "analysis/fibre_set.h"

namespace sfrscc::render {

struct Camera {
  Eigen::Matrix4d view_projection = Eigen::Matrix4d::Identity();  // world (m) → clip
  Eigen::Vector3d eye_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d forward = Eigen::Vector3d::UnitX();  // unit viewing direction
  double focal_px = 1.0;                               // image size in px of 1 m seen at 1 m depth
  int width_px = 1;
  int height_px = 1;

  // A camera on the sphere around the box centre: azimuth from +x towards +y, elevation above
  // the x–y plane, z up on the screen; far enough that the box's circumscribed sphere fits the
  // field of view (vertical, or horizontal if the image is taller than wide) with 10 % margin.
  static Camera looking_at_box(const analysis::Box& box, int width_px, int height_px, double azimuth_deg,
                               double elevation_deg, double field_of_view_deg);

  // Pixel coordinates (origin top left, y down) and normalised depth in [−1, 1] of a point.
  Eigen::Vector3d project(const Eigen::Vector3d& point_m) const;
  // Pixels per metre of a short length across the line of sight at that point.
  double pixels_per_m_at(const Eigen::Vector3d& point_m) const;
};

}  // namespace sfrscc::render
