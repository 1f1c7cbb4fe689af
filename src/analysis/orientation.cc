#include "orientation.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace sfrscc::analysis {

TensorEigen decompose_tensor(const Eigen::Matrix3d& tensor) {
  // The iterative solver (not computeDirect): accurate also for nearly degenerate tensors.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(tensor);
  if (solver.info() != Eigen::Success) {
    throw std::runtime_error("decompose_tensor: eigen-decomposition failed");
  }
  TensorEigen out;
  for (int k = 0; k < 3; ++k) {
    // Eigen sorts ascending; we want descending.
    out.values(k) = solver.eigenvalues()(2 - k);
    Eigen::Vector3d v = solver.eigenvectors().col(2 - k);
    int largest = 0;
    for (int i = 1; i < 3; ++i) {
      if (std::abs(v(i)) > std::abs(v(largest)) + 1e-12) largest = i;
    }
    if (v(largest) < 0.0) v = -v;
    out.vectors.col(k) = v;
  }
  return out;
}

void OrientationAccumulator::add(const Eigen::Vector3d& direction, double weight) {
  const double norm = direction.norm();
  if (!(norm > 0.0) || !std::isfinite(norm) || !(weight > 0.0)) {
    throw std::invalid_argument("OrientationAccumulator: zero direction or non-positive weight");
  }
  const Eigen::Vector3d p = direction / norm;
  ++fibre_count_;
  weight_ += weight;
  abs_sum_ += weight * p.cwiseAbs();
  outer_sum_ += weight * (p * p.transpose());
}

void OrientationAccumulator::add(const OrientationStats& stats) {
  fibre_count_ += stats.fibre_count;
  weight_ += stats.weight;
  abs_sum_ += stats.weight * stats.eta;
  outer_sum_ += stats.weight * stats.tensor;
}

OrientationStats OrientationAccumulator::stats() const {
  OrientationStats out;
  out.fibre_count = fibre_count_;
  out.weight = weight_;
  if (weight_ > 0.0) {
    out.eta = abs_sum_ / weight_;
    out.tensor = outer_sum_ / weight_;
    const TensorEigen eig = decompose_tensor(out.tensor);
    out.eigenvalues = eig.values;
    out.eigenvectors = eig.vectors;
  }
  return out;
}

OrientationStats orientation_stats(const FibreSet& fibres) {
  validate(fibres);
  OrientationAccumulator acc;
  for (const Eigen::Vector3d& p : fibres.direction) acc.add(p);
  return acc.stats();
}

}  // namespace sfrscc::analysis
