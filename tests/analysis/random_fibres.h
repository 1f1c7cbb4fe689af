// Deterministic random fibre scenes for the analysis tests (and the render tests).
// The uniform variates come straight from mt19937_64's bits, not from <random>'s distributions,
// so the samples are the same with every standard library.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "analysis/angles.h"
#include "analysis/fibre_set.h"

namespace sfrscc::analysis::testing {

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}

  // Uniform on [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

  // Uniform on the unit sphere (Archimedes: z uniform on [−1, 1], azimuth uniform).
  Eigen::Vector3d isotropic_direction() {
    const double z = uniform(-1.0, 1.0);
    const double phi = uniform(0.0, 2.0 * kPi);
    const double s = std::sqrt(1.0 - z * z);
    return {s * std::cos(phi), s * std::sin(phi), z};
  }

  // Uniform in the x–y plane.
  Eigen::Vector3d planar_direction() {
    const double phi = uniform(0.0, 2.0 * kPi);
    return {std::cos(phi), std::sin(phi), 0.0};
  }

 private:
  std::mt19937_64 engine_;
};

// Fibres with the given directions, all centred at `centroid_m` (no centrelines).
inline FibreSet fibres_at(const std::vector<Eigen::Vector3d>& directions,
                          const Eigen::Vector3d& centroid_m = Eigen::Vector3d::Constant(0.075)) {
  FibreSet fibres;
  fibres.direction = directions;
  fibres.centroid_m.assign(directions.size(), centroid_m);
  return fibres;
}

}  // namespace sfrscc::analysis::testing
