#include "core/mix.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace sfrscc::core {

double MixDesign::total_kg_per_m3() const {
  return cement_kg_per_m3 + sand_0_5_kg_per_m3 + sand_5_10_kg_per_m3 + gravel_10_20_kg_per_m3 + water_kg_per_m3 +
         superplasticizer_kg_per_m3 + activator_kg_per_m3 + fibres_kg_per_m3;
}

ElementGradation ElementGradation::from_mix(const MixDesign& mix, double paste_layer_m) {
  ElementGradation g;
  g.paste_layer_m = paste_layer_m;
  g.fractions.push_back({"gravel_10_20", 10e-3, 20e-3, mix.gravel_10_20_kg_per_m3, 2650.0,
                         CoreFraction::Distribution::kMassUniform});
  g.fractions.push_back({"sand_5_10", 5e-3, 10e-3, mix.sand_5_10_kg_per_m3, 2650.0,
                         CoreFraction::Distribution::kMassUniform});
  return g;
}

namespace {
[[noreturn]] void bad(const std::string& key, double value, const std::string& allowed) {
  std::ostringstream msg;
  msg << "gradation: " << key << " = " << value << ": allowed " << allowed;
  throw std::invalid_argument(msg.str());
}

double draw_diameter(const CoreFraction& c, Rng& rng) {
  const double u = rng.uniform();
  if (c.distribution == CoreFraction::Distribution::kNumberUniform) return c.d_min_m + u * (c.d_max_m - c.d_min_m);
  // Equal mass per diameter interval: number density n(D) ~ D^-3, so the CDF is
  // (a^-2 - D^-2)/(a^-2 - b^-2) and D = (a^-2 - u (a^-2 - b^-2))^(-1/2).
  const double ia = 1.0 / (c.d_min_m * c.d_min_m), ib = 1.0 / (c.d_max_m * c.d_max_m);
  return 1.0 / std::sqrt(ia - u * (ia - ib));
}
}  // namespace

ElementSet generate_elements(const ElementGradation& g, double volume_m3, double element_mass_kg, Rng& rng) {
  if (g.fractions.empty()) bad("fractions", 0, "at least one core fraction (an empty gradation gives no elements)");
  if (!(g.paste_layer_m >= 0) || g.paste_layer_m > 0.05) bad("paste_layer_m", g.paste_layer_m, "[0, 0.05] m");
  if (!(volume_m3 > 0)) bad("volume_m3", volume_m3, "> 0");
  if (!(element_mass_kg > 0)) bad("element_mass_kg", element_mass_kg, "> 0");
  ElementSet out;
  for (const auto& c : g.fractions) {
    if (!(c.d_min_m > 0)) bad(c.name + ".d_min_m", c.d_min_m, "> 0 (a core radius must be positive)");
    if (!(c.d_max_m >= c.d_min_m)) bad(c.name + ".d_max_m", c.d_max_m, ">= d_min_m");
    if (!(c.mass_kg_per_m3 >= 0)) bad(c.name + ".mass_kg_per_m3", c.mass_kg_per_m3, ">= 0");
    if (!(c.density_kg_per_m3 > 0)) bad(c.name + ".density_kg_per_m3", c.density_kg_per_m3, "> 0");
    const double target_kg = c.mass_kg_per_m3 * volume_m3;
    double mass_kg = 0;
    int count = 0;
    // Add cores while the fraction's mass is short by more than half the next core.
    for (;;) {
      const double d = draw_diameter(c, rng);
      const double m = c.density_kg_per_m3 * kPi / 6.0 * d * d * d;
      if (mass_kg + 0.5 * m > target_kg) break;
      mass_kg += m;
      ++count;
      out.core_radius_m.push_back(0.5 * d);
      out.outer_radius_m.push_back(0.5 * d + g.paste_layer_m);
    }
    out.count_per_fraction.push_back(count);
  }
  if (out.size() == 0) bad("fractions mass", 0, "enough core mass for at least one element");
  for (double r : out.outer_radius_m) out.outer_volume_m3 += 4.0 / 3.0 * kPi * r * r * r;
  out.density_kg_per_m3 = element_mass_kg / out.outer_volume_m3;
  out.density_scale = out.density_kg_per_m3 / (element_mass_kg / volume_m3);
  for (double r : out.outer_radius_m) out.mass_kg.push_back(out.density_kg_per_m3 * 4.0 / 3.0 * kPi * r * r * r);
  out.total_mass_kg = element_mass_kg;
  return out;
}

std::vector<Vec3> place_spheres(const std::vector<double>& radius_m, const Vec3& lo, const Vec3& hi, Rng& rng,
                                int attempts) {
  double r_max = 0;
  for (double r : radius_m) r_max = std::max(r_max, r);
  const double cell = 2 * r_max;
  auto cell_of = [&](const Vec3& x) {
    return Eigen::Vector3i(int(std::floor((x.x() - lo.x()) / cell)), int(std::floor((x.y() - lo.y()) / cell)),
                           int(std::floor((x.z() - lo.z()) / cell)));
  };
  auto hash = [](int i, int j, int k) { return (int64_t(i) * 73856093) ^ (int64_t(j) * 19349663) ^ (int64_t(k) * 83492791); };
  std::unordered_map<int64_t, std::vector<int>> grid;
  std::vector<Vec3> out;
  out.reserve(radius_m.size());
  // Largest first packs better; the result is returned in the input order.
  std::vector<int> order(radius_m.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = int(i);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return radius_m[a] > radius_m[b]; });
  std::vector<Vec3> placed(radius_m.size());
  for (int idx : order) {
    const double r = radius_m[idx];
    bool ok = false;
    for (int t = 0; t < attempts && !ok; ++t) {
      const Vec3 x(rng.uniform(lo.x() + r, hi.x() - r), rng.uniform(lo.y() + r, hi.y() - r),
                   rng.uniform(lo.z() + r, hi.z() - r));
      const Eigen::Vector3i c = cell_of(x);
      ok = true;
      for (int i = -1; i <= 1 && ok; ++i)
        for (int j = -1; j <= 1 && ok; ++j)
          for (int k = -1; k <= 1 && ok; ++k) {
            auto it = grid.find(hash(c.x() + i, c.y() + j, c.z() + k));
            if (it == grid.end()) continue;
            for (int o : it->second)
              if ((placed[o] - x).norm() < r + radius_m[o]) {
                ok = false;
                break;
              }
          }
      if (ok) {
        placed[idx] = x;
        grid[hash(c.x(), c.y(), c.z())].push_back(idx);
      }
    }
    if (!ok) {
      std::ostringstream msg;
      msg << "could not place sphere " << idx << " of radius " << r << " m without overlap in the box after "
          << attempts << " attempts (too many spheres for the volume)";
      throw std::runtime_error(msg.str());
    }
  }
  return placed;
}

}  // namespace sfrscc::core
