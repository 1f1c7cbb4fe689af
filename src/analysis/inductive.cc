#include "inductive.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace sfrscc::analysis {
namespace {

// Σ_k ℓ_k d_k d_kᵀ and Σ_k ℓ_k over all straight segments (d_k unit): then
// ΔL(n) = (1 − ρ)·nᵀ(Σ ℓ d dᵀ)n + ρ·Σ ℓ for any coil axis n, in one pass over the fibres.
struct SegmentMoments {
  Eigen::Matrix3d length_tensor_m = Eigen::Matrix3d::Zero();
  double length_m = 0.0;
};

SegmentMoments segment_moments(const FibreSet& fibres) {
  validate(fibres);
  SegmentMoments moments;
  for (std::size_t i = 0; i < fibres.size(); ++i) {
    const std::vector<Eigen::Vector3d> polyline = fibre_polyline(fibres, i);
    for (std::size_t k = 0; k + 1 < polyline.size(); ++k) {
      const Eigen::Vector3d d_m = polyline[k + 1] - polyline[k];
      const double length_m = d_m.norm();
      if (length_m == 0.0) continue;
      moments.length_tensor_m += d_m * d_m.transpose() / length_m;  // ℓ·d̂d̂ᵀ
      moments.length_m += length_m;
    }
  }
  return moments;
}

double response_m(const SegmentMoments& moments, const Eigen::Vector3d& n, double rho) {
  return (1.0 - rho) * n.dot(moments.length_tensor_m * n) + rho * moments.length_m;
}

void check_transverse_response(double rho) {
  if (!(rho >= 0.0 && rho < 1.0)) {
    throw std::invalid_argument("inductive test: transverse response must lie in [0, 1)");
  }
}

}  // namespace

double inductive_response_m(const FibreSet& fibres, const Eigen::Vector3d& coil_axis,
                            double transverse_response) {
  check_transverse_response(transverse_response);
  if (!(coil_axis.norm() > 0.0)) throw std::invalid_argument("inductive test: zero coil axis");
  return response_m(segment_moments(fibres), coil_axis.normalized(), transverse_response);
}

InductiveResult virtual_inductive_test(const FibreSet& fibres, double transverse_response) {
  check_transverse_response(transverse_response);
  const SegmentMoments moments = segment_moments(fibres);
  InductiveResult result;
  result.transverse_response = transverse_response;
  for (int axis = 0; axis < 3; ++axis) {
    result.response_m(axis) = response_m(moments, Eigen::Vector3d::Unit(axis), transverse_response);
  }
  const double total_m = result.response_m.sum();
  if (total_m > 0.0) {
    result.alpha = result.response_m / total_m;
    result.eta = eta_from_alpha(result.alpha);
  }
  return result;
}

double eta_from_alpha(double alpha) {
  return kInductiveEtaScale * std::pow(std::max(alpha, 0.0), kInductiveEtaExponent);
}

double alpha_from_eta(double eta) {
  return std::pow(std::max(eta, 0.0) / kInductiveEtaScale, 1.0 / kInductiveEtaExponent);
}

Eigen::Vector3d eta_from_alpha(const Eigen::Vector3d& alpha) {
  return {eta_from_alpha(alpha(0)), eta_from_alpha(alpha(1)), eta_from_alpha(alpha(2))};
}

Eigen::Vector3d alpha_from_eta(const Eigen::Vector3d& eta) {
  return {alpha_from_eta(eta(0)), alpha_from_eta(eta(1)), alpha_from_eta(eta(2))};
}

}  // namespace sfrscc::analysis
