// PNG write / read round trip (libpng).
#include "render/image.h"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

namespace sfrscc::render {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("sfrscc_render_test_" + std::to_string(getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string file_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(Image, PixelAccessIsTopDownRgba) {
  Image image(3, 2, {10, 20, 30, 255});
  image.set_pixel(2, 1, {1, 2, 3, 4});
  EXPECT_EQ(image.pixel(0, 0), (Rgba8{10, 20, 30, 255}));
  EXPECT_EQ(image.rgba[(1 * 3 + 2) * 4 + 3], 4);
  EXPECT_THROW(image.pixel(3, 0), std::out_of_range);
  EXPECT_TRUE(Image().empty());
}

TEST(Image, PngRoundTripIsExactAndDeterministic) {
  const fs::path dir = fresh_dir("png");
  Image image(37, 19);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      image.set_pixel(x, y,
                      {static_cast<std::uint8_t>(7 * x), static_cast<std::uint8_t>(13 * y),
                       static_cast<std::uint8_t>(x * y), static_cast<std::uint8_t>(255 - x)});
    }
  }
  write_png(dir / "a.png", image);
  write_png(dir / "b.png", image);
  const Image back = read_png(dir / "a.png");
  EXPECT_EQ(back.width, 37);
  EXPECT_EQ(back.height, 19);
  EXPECT_EQ(back.rgba, image.rgba);
  EXPECT_EQ(file_bytes(dir / "a.png"), file_bytes(dir / "b.png"));
  // Only the two files: the temporary names were renamed away.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2);
}

TEST(Image, ErrorsNameTheFile) {
  const fs::path dir = fresh_dir("errors");
  try {
    read_png(dir / "missing.png");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.png"), std::string::npos);
  }
  EXPECT_THROW(write_png(dir / "no_such_dir" / "x.png", Image(2, 2)), std::runtime_error);
  EXPECT_THROW(write_png(dir / "empty.png", Image()), std::invalid_argument);
  std::ofstream(dir / "not_a.png") << "text";
  EXPECT_THROW(read_png(dir / "not_a.png"), std::runtime_error);
}

}  // namespace
}  // namespace sfrscc::render
