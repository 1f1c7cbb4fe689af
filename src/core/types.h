// Basic types of the engine. SI units everywhere inside the code (m, kg, s, N).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace sfrscc::core {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

constexpr double kPi = 3.14159265358979323846;

// Gravity of the scenario frame: z up, pouring face up (paper §3.1: axis Z = pouring direction).
inline Vec3 standard_gravity_m_per_s2() { return Vec3(0.0, 0.0, -9.81); }

}  // namespace sfrscc::core
