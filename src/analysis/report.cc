#include "report.h"

namespace sfrscc::analysis {
namespace {

template <std::size_t N, typename Derived>
std::array<double, N> row_major(const Eigen::MatrixBase<Derived>& m) {
  static_assert(Derived::SizeAtCompileTime == static_cast<int>(N), "array size must match the matrix");
  std::array<double, N> out{};
  std::size_t k = 0;
  for (int i = 0; i < m.rows(); ++i) {
    for (int j = 0; j < m.cols(); ++j) out[k++] = m(i, j);
  }
  return out;
}

template <typename Derived>
void append_row_major(const Eigen::MatrixBase<Derived>& m, std::vector<double>& out) {
  const auto flat = row_major<static_cast<std::size_t>(Derived::SizeAtCompileTime)>(m);
  out.insert(out.end(), flat.begin(), flat.end());
}

std::array<double, 6> box_array(const Box& box) {
  return {box.min_m.x(), box.min_m.y(), box.min_m.z(), box.max_m.x(), box.max_m.y(), box.max_m.z()};
}

}  // namespace

OrientationReport analyse_orientation(const FibreSet& fibres, const AnalysisOptions& options) {
  return {orientation_stats(fibres), angle_histogram(fibres, options.field.histogram_bins),
          virtual_inductive_test(fibres, options.transverse_response),
          orientation_field(fibres, options.box, options.field)};
}

OrientationSummary summarise(const OrientationReport& report) {
  OrientationSummary s;
  s.fibre_count = report.global.fibre_count;
  s.eta_direct = row_major<3>(report.global.eta);
  s.alpha_inductive = row_major<3>(report.inductive.alpha);
  s.eta_inductive = row_major<3>(report.inductive.eta);
  s.transverse_response = report.inductive.transverse_response;
  s.tensor = row_major<9>(report.global.tensor);
  s.eigenvalues = row_major<3>(report.global.eigenvalues);
  s.eigenvectors = row_major<9>(report.global.eigenvectors);

  const OrientationField& field = report.field;
  s.grid = {field.grid.nx, field.grid.ny, field.grid.nz};
  s.box_m = box_array(field.box);
  s.length_weighted = field.weighting == RegionWeighting::kShaftLength;
  for (const Region& region : field.regions) {
    const std::array<double, 6> bounds_m = box_array(region.bounds);
    s.region_bounds_m.insert(s.region_bounds_m.end(), bounds_m.begin(), bounds_m.end());
    s.region_fibre_count.push_back(static_cast<std::uint32_t>(region.stats.fibre_count));
    s.region_weight.push_back(region.stats.weight);
    append_row_major(region.stats.eta, s.region_eta);
    append_row_major(region.stats.tensor, s.region_tensor);
    append_row_major(region.stats.eigenvalues, s.region_eigenvalues);
    append_row_major(region.stats.eigenvectors, s.region_eigenvectors);
  }
  return s;
}

}  // namespace sfrscc::analysis
