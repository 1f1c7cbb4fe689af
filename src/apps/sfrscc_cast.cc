// sfrscc_cast: runs a cast without any ROS master.
// This first version pours the concrete elements of the paper's mix (Table 1) into the open
// 150 mm mould and lets them settle (the element-settling scenario); scenario files, fibres
// and HDF5 output come with the cast driver.
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "core/mix.h"
#include "core/world.h"

using namespace sfrscc::core;

namespace {
void usage() {
  std::cerr << "usage: sfrscc_cast --out DIR [--mould-mm N] [--seed N] [--max-time-s T]\n";
}
}  // namespace

int main(int argc, char** argv) {
  std::string out_dir;
  double mould_m = 0.15, max_time_s = 4.0;
  uint64_t seed = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        usage();
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--out") out_dir = value();
    else if (a == "--mould-mm") mould_m = std::stod(value()) * 1e-3;
    else if (a == "--seed") seed = std::stoull(value());
    else if (a == "--max-time-s") max_time_s = std::stod(value());
    else {
      usage();
      return 2;
    }
  }
  if (out_dir.empty()) {
    usage();
    return 2;
  }
  std::filesystem::create_directories(out_dir);
  try {
    MixDesign mix;
    Rng rng(seed);
    const double volume = mould_m * mould_m * mould_m;
    ElementSet set = generate_elements(ElementGradation::from_mix(mix, 3.0e-3), volume,
                                       mix.non_fibre_kg_per_m3() * volume, rng);
    std::cout << "elements: " << set.size() << " (gravel 10-20 mm: " << set.count_per_fraction[0]
              << ", sand 5-10 mm: " << set.count_per_fraction[1] << "), element density "
              << set.density_kg_per_m3 << " kg/m^3 (scaled so the elements carry the mix's "
              << mix.non_fibre_kg_per_m3() << " kg/m^3)\n";
    const auto x = place_spheres(set.outer_radius_m, Vec3(0, 0, 0), Vec3(mould_m, mould_m, 3.0 * mould_m), rng);
    World w(WorldConfig{});
    w.set_walls(open_box_walls(Vec3::Constant(mould_m)));
    for (size_t i = 0; i < set.size(); ++i) w.add_element(x[i], set.core_radius_m[i], set.outer_radius_m[i], set.mass_kg[i]);
    w.set_time_step(w.stable_time_step_s());
    std::cout << "time step " << w.time_step_s() << " s, threads " << omp_get_max_threads() << "\n";
    const auto t0 = std::chrono::steady_clock::now();
    while (w.time_s() < max_time_s) {
      w.step(int(0.05 / w.time_step_s()));
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::printf("t = %.2f s  KE = %.3e J  contacts %zu  %.0f steps/s\n", w.time_s(), w.kinetic_energy_J(),
                  w.stats().contacts, w.step_count() / wall);
      std::fflush(stdout);
      if (w.time_s() > 0.5 && w.kinetic_energy_J() < 1e-5) break;
    }
    const std::string csv = out_dir + "/elements.csv";
    std::ofstream f(csv);
    f << "# x_m,y_m,z_m,core_radius_m,outer_radius_m,mass_kg\n";
    f.precision(17);
    const auto& E = w.elements();
    for (size_t i = 0; i < E.size(); ++i)
      f << E.position_m[i].x() << ',' << E.position_m[i].y() << ',' << E.position_m[i].z() << ','
        << E.core_radius_m[i] << ',' << E.outer_radius_m[i] << ',' << E.mass_kg[i] << '\n';
    std::cout << "settled at t = " << w.time_s() << " s; final state written to " << csv << "\n";
  } catch (const std::exception& e) {
    std::cerr << "sfrscc_cast: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
