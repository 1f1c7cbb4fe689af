#include "histogram.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "angles.h"

namespace sfrscc::analysis {

AngleHistogram::AngleHistogram(int bins) {
  if (bins < 1) throw std::invalid_argument("AngleHistogram: at least one bin");
  for (std::vector<double>& axis : weight_) axis.assign(static_cast<std::size_t>(bins), 0.0);
}

double AngleHistogram::angle_deg(const Eigen::Vector3d& direction, int axis) {
  const double c = std::abs(direction(axis)) / direction.norm();
  return deg_from_rad(std::acos(std::min(c, 1.0)));
}

void AngleHistogram::add(const Eigen::Vector3d& direction, double weight) {
  if (!(direction.norm() > 0.0) || !(weight > 0.0)) {
    throw std::invalid_argument("AngleHistogram: zero direction or non-positive weight");
  }
  for (int axis = 0; axis < 3; ++axis) {
    const int bin = std::min(static_cast<int>(angle_deg(direction, axis) / bin_width_deg()), bins() - 1);
    weight_[static_cast<std::size_t>(axis)][static_cast<std::size_t>(bin)] += weight;
  }
  total_weight_ += weight;
}

double AngleHistogram::fraction(int axis, int bin) const {
  return total_weight_ > 0.0 ? weight(axis, bin) / total_weight_ : 0.0;
}

AngleHistogram angle_histogram(const FibreSet& fibres, int bins) {
  validate(fibres);
  AngleHistogram histogram(bins);
  for (const Eigen::Vector3d& p : fibres.direction) histogram.add(p);
  return histogram;
}

}  // namespace sfrscc::analysis
