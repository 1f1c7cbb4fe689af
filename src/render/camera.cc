#include "camera.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

#include "analysis/angles.h"

namespace sfrscc::render {

using analysis::rad_from_deg;

Camera Camera::looking_at_box(const analysis::Box& box, int width_px, int height_px, double azimuth_deg,
                              double elevation_deg, double field_of_view_deg) {
  if (width_px < 1 || height_px < 1 || !(field_of_view_deg > 0.0 && field_of_view_deg < 170.0) ||
      !(std::abs(elevation_deg) < 89.0)) {
    throw std::invalid_argument("Camera: bad image size, field of view or elevation");
  }
  const double aspect = static_cast<double>(width_px) / height_px;
  const double fov_y = rad_from_deg(field_of_view_deg);
  // The narrower of the two fields of view decides the distance.
  const double fov_narrow = aspect >= 1.0 ? fov_y : 2.0 * std::atan(std::tan(0.5 * fov_y) * aspect);
  const double radius_m = 0.5 * box.size_m().norm();
  const double distance_m = 1.1 * radius_m / std::sin(0.5 * fov_narrow);
  const double az = rad_from_deg(azimuth_deg), el = rad_from_deg(elevation_deg);
  const Eigen::Vector3d to_eye(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));

  Camera camera;
  camera.width_px = width_px;
  camera.height_px = height_px;
  camera.eye_m = box.centre_m() + distance_m * to_eye;
  camera.forward = -to_eye;
  const Eigen::Vector3d right = camera.forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d up = right.cross(camera.forward);
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
  view.block<1, 3>(0, 0) = right.transpose();
  view.block<1, 3>(1, 0) = up.transpose();
  view.block<1, 3>(2, 0) = -camera.forward.transpose();
  view.block<3, 1>(0, 3) = -view.block<3, 3>(0, 0) * camera.eye_m;

  // OpenGL perspective (gluPerspective) with near and far planes hugging the sphere.
  const double near_m = distance_m - 1.5 * radius_m > 0.0 ? distance_m - 1.5 * radius_m : 0.1 * distance_m;
  const double far_m = distance_m + 1.5 * radius_m;
  const double f = 1.0 / std::tan(0.5 * fov_y);
  Eigen::Matrix4d projection = Eigen::Matrix4d::Zero();
  projection(0, 0) = f / aspect;
  projection(1, 1) = f;
  projection(2, 2) = (far_m + near_m) / (near_m - far_m);
  projection(2, 3) = 2.0 * far_m * near_m / (near_m - far_m);
  projection(3, 2) = -1.0;
  camera.view_projection = projection * view;
  camera.focal_px = 0.5 * height_px * f;
  return camera;
}

Eigen::Vector3d Camera::project(const Eigen::Vector3d& point_m) const {
  const Eigen::Vector4d clip = view_projection * point_m.homogeneous();
  const Eigen::Vector3d ndc = clip.head<3>() / clip.w();
  return {0.5 * (ndc.x() + 1.0) * width_px, 0.5 * (1.0 - ndc.y()) * height_px, ndc.z()};
}

double Camera::pixels_per_m_at(const Eigen::Vector3d& point_m) const {
  return focal_px / std::max(forward.dot(point_m - eye_m), 1e-9);
}

}  // namespace sfrscc::render
