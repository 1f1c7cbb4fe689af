// Angle constants and conversions shared by the analysis and the renderer.
#pragma once

namespace sfrscc::analysis {

inline constexpr double kPi = 3.14159265358979323846;

constexpr double deg_from_rad(double angle_rad) { return angle_rad * 180.0 / kPi; }
constexpr double rad_from_deg(double angle_deg) { return angle_deg * kPi / 180.0; }

}  // namespace sfrscc::analysis
