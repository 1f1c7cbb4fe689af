// sfrscc_render: images from an HDF5 cast file, no display needed.
//   sfrscc_render FILE.h5 --out DIR [--snapshot N] [--size PX]
// Default: the final state (or the last snapshot of an unfinished cast).
#include <iostream>

#include "apps/cast.h"

int main(int argc, char** argv) {
  using namespace sfrscc;
  if (argc < 2) {
    std::cerr << "usage: sfrscc_render FILE.h5 --out DIR [--snapshot N] [--size PX]\n";
    return 2;
  }
  const std::string file = argv[1];
  std::string out;
  long snapshot = -1;
  int size = 0;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--out") out = argv[i + 1];
    else if (a == "--snapshot") snapshot = std::stol(argv[i + 1]);
    else if (a == "--size") size = std::stoi(argv[i + 1]);
    else {
      std::cerr << "sfrscc_render: unknown option " << a << "\n";
      return 2;
    }
  }
  if (out.empty()) {
    std::cerr << "sfrscc_render: --out DIR is required\n";
    return 2;
  }
  try {
    io::CastFileReader reader(file);
    const io::Scenario scenario = io::parse_scenario(reader.scenario_text(), file + ":/scenario");
    if (snapshot >= long(reader.snapshot_count())) throw std::runtime_error("snapshot index out of range");
    const io::Snapshot s = snapshot >= 0 ? reader.read_snapshot(size_t(snapshot))
                           : reader.has_final() ? reader.read_final()
                                                : reader.read_snapshot(reader.snapshot_count() - 1);
    // Fibre centrelines from the stored poses and the scenario's fibre shape.
    const core::FibreGeometry g = core::FibreGeometry::build(apps::fibre_shape_from(scenario.fibre));
    const auto& c = s.arrays.at(io::cast_paths::kFibreCentroid).data;
    const auto& q = s.arrays.at(io::cast_paths::kFibreQuaternion).data;
    analysis::FibreSet fibres;
    fibres.shaft_length_m = scenario.fibre.length_m;
    for (size_t f = 0; f < c.size() / 3; ++f) {
      const core::Vec3 x(c[3 * f], c[3 * f + 1], c[3 * f + 2]);
      const core::Quat o(q[4 * f], q[4 * f + 1], q[4 * f + 2], q[4 * f + 3]);
      fibres.centroid_m.push_back(x);
      fibres.direction.push_back(o * core::Vec3::UnitX());
      std::vector<Eigen::Vector3d> line;
      for (const auto& p : g.centreline_m) line.push_back(x + o * p);
      fibres.centreline_m.push_back(line);
    }
    analysis::AnalysisOptions opt;
    opt.box.max_m = core::Vec3(scenario.formwork.size_m[0], scenario.formwork.size_m[1], scenario.formwork.size_m[2]);
    opt.field.grid = {scenario.output.grid[0], scenario.output.grid[1], scenario.output.grid[2]};
    for (const auto& img : apps::write_images(out, fibres, opt, size > 0 ? size : scenario.output.image_size_px,
                                              scenario.output.experimental, scenario.name))
      std::cout << img << "\n";
  } catch (const std::exception& e) {
    std::cerr << "sfrscc_render: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
