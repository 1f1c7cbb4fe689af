#include "core/walls.h"

#include <algorithm>
#include <stdexcept>
#include <sstream>

namespace sfrscc::core {

Wall plane_wall(const Vec3& inward_normal, double offset_m) {
  Wall w;
  w.normal = inward_normal.normalized();
  w.offset_m = offset_m;
  return w;
}

Wall frustum_wall(const Frustum& f, const WallMotion& motion) {
  if (!(f.base_radius_m > 0) || !(f.top_radius_m > 0) || !(f.height_m > 0)) {
    std::ostringstream msg;
    msg << "frustum wall: base radius " << f.base_radius_m << " m, top radius " << f.top_radius_m << " m and height "
        << f.height_m << " m must all be > 0";
    throw std::invalid_argument(msg.str());
  }
  if (!(motion.end_s >= motion.start_s)) throw std::invalid_argument("wall motion: end_s must be >= start_s");
  Wall w;
  w.shape = WallShape::kFrustum;
  w.frustum = f;
  w.motion = motion;
  return w;
}

void set_wall_time(Wall& w, double t_s) {
  const WallMotion& m = w.motion;
  const double moved_s = std::clamp(t_s, m.start_s, m.end_s) - m.start_s;
  w.displacement_m = m.velocity_m_per_s * moved_s;
  w.velocity_m_per_s = (t_s >= m.start_s && t_s < m.end_s) ? m.velocity_m_per_s : Vec3::Zero();
}

double frustum_distance_m(const Wall& w, const Vec3& x_m, Vec3& normal) {
  const Frustum& f = w.frustum;
  const Vec3 p = x_m - w.displacement_m - f.base_centre_m;
  const double r = std::hypot(p.x(), p.y());
  // Radial unit vector; on the axis any horizontal direction will do (the shell is far away).
  const Vec3 e_r = r > 1e-12 ? Vec3(p.x() / r, p.y() / r, 0.0) : Vec3::UnitX();
  // The generatrix as a segment A = (R_b, 0) -> B = (R_t, H) in the (r, z) half-plane; the
  // closest point is A + s (B - A), s = clamp(((r, z) - A).(B - A) / |B - A|^2, 0, 1).
  const double dr = f.top_radius_m - f.base_radius_m, dz = f.height_m;
  const double len2 = dr * dr + dz * dz;
  const double s = std::clamp(((r - f.base_radius_m) * dr + p.z() * dz) / len2, 0.0, 1.0);
  const double gap_r = r - (f.base_radius_m + s * dr), gap_z = p.z() - s * dz;
  const double dist = std::hypot(gap_r, gap_z);
  if (dist > 1e-15) {
    normal = (gap_r / dist) * e_r + (gap_z / dist) * Vec3::UnitZ();
  } else {
    // On the surface: the inward normal of the generatrix, (-dz, dr)/|B - A| in (r, z).
    const double len = std::sqrt(len2);
    normal = (-dz / len) * e_r + (dr / len) * Vec3::UnitZ();
  }
  return dist;
}

}  // namespace sfrscc::core
