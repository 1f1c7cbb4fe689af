#include "core/placement.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace sfrscc::core {

namespace {

// Uniform hash grid of points (cell size >= twice the largest query radius).
class PointGrid {
 public:
  explicit PointGrid(double cell_m) : cell_(cell_m) {}
  void insert(const Vec3& x, int id) {
    cells_[key(cell_of(x))].push_back({x, id});
  }
  // True when a stored point lies closer than `reach(id)` to x.
  template <class Reach>
  bool any_within(const Vec3& x, Reach reach) const {
    const Eigen::Vector3i c = cell_of(x);
    for (int i = -1; i <= 1; ++i)
      for (int j = -1; j <= 1; ++j)
        for (int k = -1; k <= 1; ++k) {
          auto it = cells_.find(key(c + Eigen::Vector3i(i, j, k)));
          if (it == cells_.end()) continue;
          for (const auto& e : it->second) {
            const double r = reach(e.id);
            if ((e.x - x).squaredNorm() < r * r) return true;
          }
        }
    return false;
  }

 private:
  struct Entry {
    Vec3 x;
    int id;
  };
  Eigen::Vector3i cell_of(const Vec3& x) const {
    return Eigen::Vector3i(int(std::floor(x.x() / cell_)), int(std::floor(x.y() / cell_)), int(std::floor(x.z() / cell_)));
  }
  static int64_t key(const Eigen::Vector3i& c) {
    return (int64_t(c.x()) * 73856093) ^ (int64_t(c.y()) * 19349663) ^ (int64_t(c.z()) * 83492791);
  }
  double cell_;
  std::unordered_map<int64_t, std::vector<Entry>> cells_;
};

}  // namespace

std::vector<FibrePose> place_fibres(int count, const FibreGeometry& g, const Vec3& lo, const Vec3& hi, Rng& rng,
                                    const std::vector<Vec3>& obstacle_centre, const std::vector<double>& obstacle_radius,
                                    int attempts) {
  if (count < 0) throw std::invalid_argument("fibre count must be >= 0");
  const double r = g.sphere_radius_m;
  double r_obs_max = 0;
  for (double x : obstacle_radius) r_obs_max = std::max(r_obs_max, x);
  PointGrid obstacles(2 * (r_obs_max + r) + 1e-9);
  for (size_t i = 0; i < obstacle_centre.size(); ++i) obstacles.insert(obstacle_centre[i], int(i));
  PointGrid members(2 * r);
  std::vector<FibrePose> out;
  out.reserve(count);
  std::vector<Vec3> trial(g.member_m.size());
  for (int f = 0; f < count; ++f) {
    bool placed = false;
    for (int t = 0; t < attempts && !placed; ++t) {
      const Quat q = rng.rotation();
      const Mat3 R = q.toRotationMatrix();
      // Centre drawn where the fibre's bounding sphere might fit, then every member checked.
      const Vec3 c(rng.uniform(lo.x(), hi.x()), rng.uniform(lo.y(), hi.y()), rng.uniform(lo.z(), hi.z()));
      placed = true;
      for (size_t k = 0; k < g.member_m.size() && placed; ++k) {
        const Vec3 x = c + R * g.member_m[k];
        trial[k] = x;
        if ((x.array() - r < lo.array()).any() || (x.array() + r > hi.array()).any()) placed = false;
      }
      for (size_t k = 0; k < trial.size() && placed; ++k) {
        if (obstacles.any_within(trial[k], [&](int id) { return obstacle_radius[id] + r; })) placed = false;
        else if (members.any_within(trial[k], [&](int) { return 2 * r; })) placed = false;
      }
      if (placed) {
        for (const auto& x : trial) members.insert(x, f);
        out.push_back({c, q});
      }
    }
    if (!placed) {
      std::ostringstream msg;
      msg << "fibre " << f << " of " << count << " could not be placed without overlap after " << attempts
          << " attempts: the fibre dose does not fit in the volume";
      throw std::runtime_error(msg.str());
    }
  }
  return out;
}

}  // namespace sfrscc::core
