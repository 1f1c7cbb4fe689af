#include "core/fibre_geometry.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>

namespace sfrscc::core {

namespace {

std::vector<Vec3> build_centreline(const FibreShape& s) {
  if (s.kind == FibreShape::Kind::kStraight) return {Vec3(-s.length_m / 2, 0, 0), Vec3(s.length_m / 2, 0, 0)};
  const double a = s.bend_angle_deg * kPi / 180.0;
  // Segment angles from the shaft outwards: +a, 0, -a (three bends: +a, -a, -a), 4D shape.
  std::vector<double> angles;
  for (size_t i = 0; i < s.hook_segments_m.size(); ++i) angles.push_back(i == 0 ? a : (i == 1 ? 0.0 : -a));
  double hook_dx = 0;
  for (size_t i = 0; i < angles.size(); ++i) hook_dx += s.hook_segments_m[i] * std::cos(angles[i]);
  const double shaft_m = s.length_m - 2.0 * hook_dx;
  if (shaft_m <= 0) throw std::invalid_argument("fibre hook segments longer than the fibre");
  std::vector<Vec3> right{Vec3(shaft_m / 2, 0, 0)};
  for (size_t i = 0; i < angles.size(); ++i)
    right.push_back(right.back() + s.hook_segments_m[i] * Vec3(std::cos(angles[i]), std::sin(angles[i]), 0));
  std::vector<Vec3> line;
  for (auto it = right.rbegin(); it != right.rend(); ++it) line.push_back(Vec3(-it->x(), it->y(), 0));
  line.insert(line.end(), right.begin(), right.end());
  return line;
}

Vec3 point_at_arc(const std::vector<Vec3>& line, double t) {
  for (size_t i = 0; i + 1 < line.size(); ++i) {
    const double len = (line[i + 1] - line[i]).norm();
    if (t <= len || i + 2 == line.size()) return line[i] + (line[i + 1] - line[i]) * (t / len);
    t -= len;
  }
  return line.back();
}

Mat3 skew(const Vec3& r) {
  Mat3 m;
  m << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  return m;
}

}  // namespace

FibreGeometry FibreGeometry::build(const FibreShape& s) {
  if (s.sphere_count < 2) throw std::invalid_argument("fibre sphere_count must be >= 2");
  if (s.length_m <= 0 || s.diameter_m <= 0) throw std::invalid_argument("fibre length and diameter must be > 0");
  FibreGeometry g;
  std::vector<Vec3> line = build_centreline(s);
  const double r_wire = s.diameter_m / 2;
  const double area = kPi * r_wire * r_wire;
  // Mass, centre and inertia of the wire: one solid cylinder per straight segment.
  double mass = 0;
  Vec3 first_moment = Vec3::Zero();
  for (size_t i = 0; i + 1 < line.size(); ++i) {
    const double m = s.steel_density_kg_per_m3 * area * (line[i + 1] - line[i]).norm();
    mass += m;
    first_moment += m * 0.5 * (line[i] + line[i + 1]);
  }
  const Vec3 com = first_moment / mass;
  for (auto& p : line) p -= com;
  Mat3 inertia = Mat3::Zero();
  double developed = 0;
  for (size_t i = 0; i + 1 < line.size(); ++i) {
    const Vec3 d = line[i + 1] - line[i];
    const double len = d.norm();
    developed += len;
    const Vec3 u = d / len;
    const double m = s.steel_density_kg_per_m3 * area * len;
    const Vec3 c = 0.5 * (line[i] + line[i + 1]);
    // Solid cylinder about its centre: axial m r^2/2, transverse m (3 r^2 + l^2)/12.
    const Mat3 uu = u * u.transpose();
    Mat3 own = m * r_wire * r_wire / 2 * uu + m * (3 * r_wire * r_wire + len * len) / 12 * (Mat3::Identity() - uu);
    inertia += own + m * (c.squaredNorm() * Mat3::Identity() - c * c.transpose());  // parallel axes
  }
  // The shape is mirror-symmetric about the body y–z plane and planar in x–y, so the body axes
  // are principal: off-diagonal terms vanish up to rounding.
  if (std::abs(inertia(0, 1)) > 1e-9 * inertia.trace() || std::abs(inertia(0, 2)) > 1e-9 * inertia.trace())
    throw std::logic_error("fibre body axes are not principal");
  g.centreline_m = line;
  g.developed_length_m = developed;
  g.mass_kg = mass;
  g.principal_inertia_kg_m2 = inertia.diagonal();
  g.sphere_radius_m = r_wire;
  g.straight_wire_mass_kg = s.steel_density_kg_per_m3 * area * s.length_m;
  // Member spheres: first and last flush with the tips, equal arc length between
  // (spacing (61.87 - 0.75)/130 = 0.470 mm for the default 4D fibre).
  const int n = s.sphere_count;
  for (int k = 0; k < n; ++k)
    g.member_m.push_back(point_at_arc(line, r_wire + (developed - 2 * r_wire) * k / (n - 1)));
  for (const auto& m : g.member_m) g.bounding_radius_m = std::max(g.bounding_radius_m, m.norm() + r_wire);
  g.update_effective_mass();
  return g;
}

namespace {
double min_effective_mass(const std::vector<Vec3>& members, double sphere_radius_m, double mass_kg, const Mat3& inv_inertia) {
  double m_eff_min = mass_kg;
  const Vec3 offsets[5] = {Vec3::Zero(), Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0, 0, 1), Vec3(0, 0, -1)};
  for (const auto& c : members) {
    for (const auto& o : offsets) {
      const Vec3 r = c + sphere_radius_m * o;
      const Mat3 a = skew(r).transpose() * inv_inertia * skew(r);
      const double lambda_max = Eigen::SelfAdjointEigenSolver<Mat3>(a, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
      m_eff_min = std::min(m_eff_min, 1.0 / (1.0 / mass_kg + lambda_max));
    }
  }
  return m_eff_min;
}
}  // namespace

void FibreGeometry::update_effective_mass() {
  Vec3 inv = principal_inertia_kg_m2.cwiseInverse();
  min_effective_mass_kg = min_effective_mass(member_m, sphere_radius_m, mass_kg, inv.asDiagonal());
  inv.x() = 0;  // frozen spin: no response about the shaft
  min_effective_mass_frozen_spin_kg = min_effective_mass(member_m, sphere_radius_m, mass_kg, inv.asDiagonal());
}

int fibre_count_for_dosage(double dosage_kg_per_m3, double volume_m3, const FibreGeometry& g) {
  return static_cast<int>(std::lround(dosage_kg_per_m3 * volume_m3 / g.straight_wire_mass_kg));
}

}  // namespace sfrscc::core
