// An RGBA8 image, rows top-down, and PNG files (libpng).
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

namespace sfrscc::render {

struct Rgba8 {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
  bool operator==(const Rgba8& o) const { return r == o.r && g == o.g && b == o.b && a == o.a; }
};

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // width·height·4 bytes, first row at the top

  Image() = default;
  Image(int width_px, int height_px, Rgba8 fill = {255, 255, 255, 255});

  bool empty() const { return width == 0 || height == 0; }
  Rgba8 pixel(int x, int y) const;  // throws std::out_of_range outside the image
  void set_pixel(int x, int y, Rgba8 colour);
};

// Writes an 8-bit RGBA PNG (no time stamp: the same image gives the same bytes). The file is
// written next to `path` under a temporary name and renamed, so a reader (a viewer refreshing a
// live image) never sees half a file. Throws std::runtime_error with libpng's message.
void write_png(const std::filesystem::path& path, const Image& image);

// Reads any PNG, converted to 8-bit RGBA. Throws std::runtime_error.
Image read_png(const std::filesystem::path& path);

}  // namespace sfrscc::render
