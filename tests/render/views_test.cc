// write_views: the three PNGs, and nothing outside the output folder.
#include "render/views.h"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include "render/image.h"

namespace sfrscc::render {
namespace {

namespace fs = std::filesystem;

std::set<std::string> names_in(const fs::path& dir) {
  std::set<std::string> names;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir))
    names.insert(entry.path().filename().string());
  return names;
}

std::string file_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(Views, WritesThreePngsOnlyInsideTheOutputDir) {
  const fs::path parent = fs::temp_directory_path() / ("sfrscc_views_test_" + std::to_string(getpid()));
  fs::remove_all(parent);
  fs::create_directories(parent);
  const fs::path out = parent / "cast" / "images";  // created by write_views

  analysis::FibreSet fibres;
  fibres.centroid_m = {{0.03, 0.03, 0.03}, {0.1, 0.08, 0.12}, {0.07, 0.12, 0.05}};
  fibres.direction = {{1, 1, 0}, {0, 1, 0.3}, {0.2, 0.1, 1}};
  const Eigen::Vector3d c1b_eta(0.5316, 0.5262, 0.4151);  // Table 4 of the paper
  const ViewPaths paths = write_views(out, fibres, analysis::Box{}, {}, c1b_eta, "C1-B");

  EXPECT_EQ(names_in(parent), (std::set<std::string>{"cast"}));
  EXPECT_EQ(names_in(parent / "cast"), (std::set<std::string>{"images"}));
  EXPECT_EQ(names_in(out), (std::set<std::string>{"top.png", "side.png", "fibres.png"}));
  EXPECT_EQ(paths.top, out / "top.png");
  for (const fs::path& path : {paths.top, paths.side, paths.fibres}) {
    const Image image = read_png(path);
    EXPECT_EQ(image.width, kDefaultImageSize_px);
    EXPECT_EQ(image.height, kDefaultImageSize_px);
  }
  // The same input gives the same files, byte for byte (a renderer reused this time).
  const std::string top = file_bytes(paths.top), fibres_png = file_bytes(paths.fibres);
  Renderer renderer;
  write_views(renderer, out, fibres, analysis::Box{}, {}, c1b_eta, "C1-B");
  EXPECT_EQ(file_bytes(paths.top), top);
  EXPECT_EQ(file_bytes(paths.fibres), fibres_png);
  EXPECT_EQ(names_in(out).size(), 3u);
  fs::remove_all(parent);
}

}  // namespace
}  // namespace sfrscc::render
