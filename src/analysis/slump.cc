#include "slump.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <sstream>

namespace sfrscc::analysis {

namespace {
constexpr double kPi = 3.14159265358979323846;

void require_positive(const char* what, double v) {
  if (!(v > 0) || !std::isfinite(v)) {
    std::ostringstream msg;
    msg << "Roussel & Coussot: " << what << " = " << v << " must be a finite number > 0";
    throw std::invalid_argument(msg.str());
  }
}

// Extent of the heap along one axis: spheres inside the strip, projected on the axis; from the
// centre outwards on each side, the edge grows while the next surface starts within max_gap.
double extent_m(const std::vector<double>& position, const std::vector<double>& radius, double centre,
                double max_gap) {
  // position holds the projected centres; walk right and left from the centre.
  std::vector<size_t> order(position.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return position[a] < position[b]; });
  double right = centre, left = centre;
  bool any = false;
  // Right: spheres in increasing position; those overlapping the centre start the edge.
  for (size_t k : order) {
    const double lo = position[k] - radius[k], hi = position[k] + radius[k];
    if (hi < centre) continue;
    if (lo > right + max_gap) break;
    right = std::max(right, hi);
    any = true;
  }
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    const size_t k = *it;
    const double lo = position[k] - radius[k], hi = position[k] + radius[k];
    if (lo > centre) continue;
    if (hi < left - max_gap) break;
    left = std::min(left, lo);
    any = true;
  }
  return any ? right - left : 0.0;
}
}  // namespace

double frustum_volume_m3(double D, double d, double h) { return kPi * h * (D * D + D * d + d * d) / 12.0; }

double roussel_coussot_yield_stress_Pa(double rho, double g, double volume, double radius) {
  require_positive("density", rho);
  require_positive("gravity", g);
  require_positive("volume", volume);
  require_positive("radius", radius);
  return 225.0 * rho * g * volume * volume / (128.0 * kPi * kPi * std::pow(radius, 5));
}

double roussel_coussot_radius_m(double rho, double g, double volume, double tau0) {
  require_positive("yield stress", tau0);
  // R^5 = 225 rho g Omega^2 / (128 pi^2 tau0).
  return std::pow(roussel_coussot_yield_stress_Pa(rho, g, volume, 1.0) / tau0, 0.2);
}

SpreadDiameters spread_diameters(const std::vector<Eigen::Vector3d>& x, const std::vector<double>& r,
                                 const SpreadOptions& o) {
  if (x.size() != r.size()) throw std::invalid_argument("spread_diameters: centres and radii differ in count");
  std::vector<double> px, rx, py, ry;
  for (size_t i = 0; i < x.size(); ++i) {
    if (std::abs(x[i].y() - o.centre_m.y()) < o.band_half_width_m) {
      px.push_back(x[i].x());
      rx.push_back(r[i]);
    }
    if (std::abs(x[i].x() - o.centre_m.x()) < o.band_half_width_m) {
      py.push_back(x[i].y());
      ry.push_back(r[i]);
    }
  }
  SpreadDiameters d;
  d.d_x_m = extent_m(px, rx, o.centre_m.x(), o.max_gap_m);
  d.d_y_m = extent_m(py, ry, o.centre_m.y(), o.max_gap_m);
  return d;
}

double time_to_diameter_s(const std::vector<double>& t, const std::vector<double>& d, double target) {
  for (size_t i = 0; i < t.size() && i < d.size(); ++i) {
    if (d[i] < target) continue;
    if (i == 0) return t[0];
    // Linear interpolation between the last sample below and this one.
    const double f = (target - d[i - 1]) / (d[i] - d[i - 1]);
    return t[i - 1] + f * (t[i] - t[i - 1]);
  }
  return -1.0;
}

}  // namespace sfrscc::analysis
