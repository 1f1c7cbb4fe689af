// Everything the analysis says about one fibre set, and a flat summary of it for the HDF5 cast
// file and the ROS `~orientation` message (interfaces.md).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "fibre_set.h"
#include "histogram.h"
#include "inductive.h"
#include "orientation.h"
#include "regions.h"

namespace sfrscc::analysis {

struct AnalysisOptions {
  Box box;
  FieldOptions field;
  double transverse_response = kDefaultTransverseResponse;  // ρ of the virtual inductive test
};

struct OrientationReport {
  OrientationStats global;    // direct η and a, one weight per fibre
  AngleHistogram histogram;   // global θ histograms
  InductiveResult inductive;  // virtual inductive test: ΔL, α, η through the conversion
  OrientationField field;     // per region
};

OrientationReport analyse_orientation(const FibreSet& fibres, const AnalysisOptions& options = {});

// Plain arrays only. Matrices are row-major; the columns of `eigenvectors` are the eigenvectors
// (matrix element (i, k) = component i of eigenvector k). Region r = ix + nx·(iy + ny·iz).
struct OrientationSummary {
  std::uint64_t fibre_count = 0;
  std::array<double, 3> eta_direct{};
  std::array<double, 3> alpha_inductive{};
  std::array<double, 3> eta_inductive{};
  double transverse_response = kDefaultTransverseResponse;
  std::array<double, 9> tensor{};
  std::array<double, 3> eigenvalues{};
  std::array<double, 9> eigenvectors{};

  std::array<std::int32_t, 3> grid{};             // nx, ny, nz
  std::array<double, 6> box_m{};                  // min x, y, z, max x, y, z
  bool length_weighted = false;                   // RegionWeighting::kShaftLength
  std::vector<double> region_bounds_m;            // 6 per region, as box_m
  std::vector<std::uint32_t> region_fibre_count;  // 1 per region
  std::vector<double> region_weight;              // 1 per region
  std::vector<double> region_eta;                 // 3 per region
  std::vector<double> region_tensor;              // 9 per region
  std::vector<double> region_eigenvalues;         // 3 per region
  std::vector<double> region_eigenvectors;        // 9 per region
};

OrientationSummary summarise(const OrientationReport& report);

}  // namespace sfrscc::analysis
