// Formwork walls: planes (the mould, the base plate) and the conical (frustum) shell of the
// Abrams cone of the slump-flow test (EN 12350-8), each with an optional prescribed motion
// (the cone is lifted vertically at a given speed).
//
// The engine asks a wall three things, all here so that the force loop does not know shapes:
// the gap from a sphere centre to the wall surface, the unit normal pointing from the wall to
// the centre (the direction of a repulsive force on the sphere), and the wall's velocity
// (it enters the contact's relative velocity, so a lifting cone drags the concrete it touches).
#pragma once

#include <cmath>
#include <cstdint>

#include "core/types.h"

namespace sfrscc::core {

enum class WallShape : uint8_t {
  kPlane,    // half-space n.x >= offset is inside; signed distance n.x - offset
  kFrustum,  // lateral surface of a truncated cone about a vertical axis (a thin shell, open at both ends)
};

// The Abrams cone's geometry at its initial pose: lower rim centre, rim radii, height (z up).
struct Frustum {
  Vec3 base_centre_m = Vec3::Zero();
  double base_radius_m = 0.100;  // EN 12350-8: base Ø 200 mm
  double top_radius_m = 0.050;   // top Ø 100 mm
  double height_m = 0.300;
};

// Prescribed motion: translation at velocity_m_per_s during [start_s, end_s), at rest before
// and after (displacement v*(clamp(t, start, end) - start)). Default: never moves.
struct WallMotion {
  Vec3 velocity_m_per_s = Vec3::Zero();
  double start_s = 0.0;
  double end_s = 0.0;
};

// A formwork wall. Aggregate-initialisable as Wall{normal, offset} for a fixed plane.
struct Wall {
  Vec3 normal = Vec3::UnitZ();  // plane: unit inward normal
  double offset_m = 0.0;        // plane: n.x = offset on the surface
  WallShape shape = WallShape::kPlane;
  Frustum frustum{};            // shape kFrustum
  WallMotion motion{};
  // Current pose and velocity, from `motion` at the time of the force evaluation
  // (set_wall_time); a wall is a rigid translation of its initial pose.
  Vec3 displacement_m = Vec3::Zero();
  Vec3 velocity_m_per_s = Vec3::Zero();
};

// A fixed plane and the lifted cone.
Wall plane_wall(const Vec3& inward_normal, double offset_m);
Wall frustum_wall(const Frustum& f, const WallMotion& motion = {});

// Pose and velocity of the wall at time t from its motion.
void set_wall_time(Wall& w, double t_s);

// Frustum: unsigned distance from x to the lateral surface (a segment in the (r, z) half-plane,
// so below or above the shell the distance is to the nearest rim), and the unit normal from
// the closest surface point to x. On the surface itself the normal points to the axis (inside).
double frustum_distance_m(const Wall& w, const Vec3& x_m, Vec3& normal);

// Distance from a sphere centre x to the wall surface (plane: signed, > 0 inside) and the unit
// normal from the wall towards x (the direction a repulsive force pushes the sphere).
inline double wall_distance_m(const Wall& w, const Vec3& x_m, Vec3& normal) {
  if (w.shape == WallShape::kPlane) {
    normal = w.normal;
    return w.normal.dot(x_m - w.displacement_m) - w.offset_m;
  }
  return frustum_distance_m(w, x_m, normal);
}
inline double wall_distance_m(const Wall& w, const Vec3& x_m) {
  Vec3 n;
  return wall_distance_m(w, x_m, n);
}

}  // namespace sfrscc::core
