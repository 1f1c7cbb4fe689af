#include "core/mortar.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

namespace sfrscc::core {

namespace {
// At most this many nodes per axis: a body that flew far away coarsens the grid instead of
// allocating a huge one (the field only matters where the fibres are, inside the concrete).
constexpr int kMaxNodesPerAxis = 256;
}  // namespace

void MortarField::build(const std::vector<Vec3>& x, const std::vector<Vec3>& v, const std::vector<double>& m,
                        const std::vector<double>& vol, double cell_m) {
  momentum_.clear();
  mass_.clear();
  volume_.clear();
  if (!(cell_m > 0)) return;
  // Non-finite bodies are left out here (World::check_finite reports them after the step with
  // the body's name; an index computed from NaN would be undefined behaviour).
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (size_t e = 0; e < x.size(); ++e) {
    if (!x[e].allFinite() || !v[e].allFinite()) continue;
    lo = lo.cwiseMin(x[e]);
    hi = hi.cwiseMax(x[e]);
  }
  if (!(lo.x() <= hi.x())) return;  // no finite element
  cell_m_ = std::max(cell_m, (hi - lo).maxCoeff() / double(kMaxNodesPerAxis - 3));
  origin_m_ = lo - Vec3::Constant(cell_m_);
  for (int a = 0; a < 3; ++a) n_[a] = int(std::ceil((hi[a] - lo[a]) / cell_m_)) + 3;
  const size_t nodes = size_t(n_[0]) * size_t(n_[1]) * size_t(n_[2]);
  momentum_.assign(nodes, Vec3::Zero());
  mass_.assign(nodes, 0.0);
  volume_.assign(nodes, 0.0);
  for (size_t e = 0; e < x.size(); ++e) {
    if (!x[e].allFinite() || !v[e].allFinite()) continue;
    const Vec3 g = (x[e] - origin_m_) / cell_m_;
    const int i = int(std::floor(g.x())), j = int(std::floor(g.y())), k = int(std::floor(g.z()));
    const Vec3 f(g.x() - i, g.y() - j, g.z() - k);
    for (int c = 0; c < 8; ++c) {
      const int di = c & 1, dj = (c >> 1) & 1, dk = (c >> 2) & 1;
      const double w = (di ? f.x() : 1 - f.x()) * (dj ? f.y() : 1 - f.y()) * (dk ? f.z() : 1 - f.z());
      const size_t n = node(i + di, j + dj, k + dk);
      momentum_[n] += w * m[e] * v[e];
      mass_[n] += w * m[e];
      volume_[n] += w * vol[e];
    }
  }
}

MortarField::Sample MortarField::sample(const Vec3& x_m) const {
  Sample s;
  if (mass_.empty() || !x_m.allFinite()) return s;
  const Vec3 g = (x_m - origin_m_) / cell_m_;
  // Outside the grid (tested in floating point before any conversion to int): no mortar.
  for (int a = 0; a < 3; ++a)
    if (!(g[a] >= 0.0 && g[a] < double(n_[a] - 1))) return s;
  const int i = int(std::floor(g.x())), j = int(std::floor(g.y())), k = int(std::floor(g.z()));
  const Vec3 f(g.x() - i, g.y() - j, g.z() - k);
  Vec3 P = Vec3::Zero();
  double M = 0, V = 0;
  for (int c = 0; c < 8; ++c) {
    const int di = c & 1, dj = (c >> 1) & 1, dk = (c >> 2) & 1;
    const double w = (di ? f.x() : 1 - f.x()) * (dj ? f.y() : 1 - f.y()) * (dk ? f.z() : 1 - f.z());
    const size_t n = node(i + di, j + dj, k + dk);
    P += w * momentum_[n];
    M += w * mass_[n];
    V += w * volume_[n];
  }
  if (M > 0) s.velocity_m_per_s = P / M;
  s.solid_fraction = V / (cell_m_ * cell_m_ * cell_m_);
  return s;
}

double slender_body_drag_per_length(double viscosity_Pa_s, double aspect_ratio) {
  return 4.0 * kPi * viscosity_Pa_s / (std::log(2.0 * aspect_ratio) + 0.5);
}

RigidVelocity implicit_drag_step(const RigidVelocity& now, double mass_kg, const Mat3& J, const std::vector<Vec3>& r,
                                 const std::vector<double>& c, const std::vector<Vec3>& u, double h) {
  // Drag at sample j: c_j (u_j - v - w x r_j) = c_j (u_j - v + [r_j]x w). Summed:
  //   F = b_F - C v + S w,   T = b_T - S v + K w,
  // C = sum c, S = sum c [r]x (skew), K = sum c [r]x[r]x (negative semi-definite),
  // b_F = sum c u, b_T = sum c r x u. Backward Euler:
  //   [(m + hC) I, -hS; hS, J - hK] [v'; w'] = [m v + h b_F; J w + h b_T]
  // (symmetric, since S^T = -S, and positive definite).
  auto skew = [](const Vec3& a) {
    Mat3 s;
    s << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
    return s;
  };
  double C = 0;
  Mat3 S = Mat3::Zero(), K = Mat3::Zero();
  Vec3 bF = Vec3::Zero(), bT = Vec3::Zero();
  for (size_t j = 0; j < r.size(); ++j) {
    if (!(c[j] > 0)) continue;
    const Mat3 X = skew(r[j]);
    C += c[j];
    S += c[j] * X;
    K += c[j] * X * X;
    bF += c[j] * u[j];
    bT += c[j] * r[j].cross(u[j]);
  }
  if (!(C > 0)) return now;
  Eigen::Matrix<double, 6, 6> A;
  A.block<3, 3>(0, 0) = (mass_kg + h * C) * Mat3::Identity();
  A.block<3, 3>(0, 3) = -h * S;
  A.block<3, 3>(3, 0) = h * S;
  A.block<3, 3>(3, 3) = J - h * K;
  Eigen::Matrix<double, 6, 1> rhs;
  rhs.head<3>() = mass_kg * now.v + h * bF;
  rhs.tail<3>() = J * now.w + h * bT;
  const Eigen::Matrix<double, 6, 1> x = A.ldlt().solve(rhs);
  return {x.head<3>(), x.tail<3>()};
}

}  // namespace sfrscc::core
