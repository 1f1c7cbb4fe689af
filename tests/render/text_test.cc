// FreeType text blended into images.
#include "render/text.h"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace sfrscc::render {
namespace {

struct InkBox {
  int min_x = 1 << 30, min_y = 1 << 30, max_x = -1, max_y = -1, pixels = 0;
};

InkBox ink(const Image& image) {
  InkBox box;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      if (image.pixel(x, y).r < 128) {
        box.min_x = std::min(box.min_x, x);
        box.max_x = std::max(box.max_x, x);
        box.min_y = std::min(box.min_y, y);
        box.max_y = std::max(box.max_y, y);
        ++box.pixels;
      }
    }
  }
  return box;
}

TEST(Text, DrawsInsideItsMeasuredBox) {
  TextRenderer text;
  const std::string label = "η = 0.493 (x–y) θ";
  const TextRenderer::Extent extent = text.measure(label, 24);
  EXPECT_GT(extent.width_px, 150);
  EXPECT_LT(extent.width_px, 260);
  EXPECT_GT(extent.ascent_px, 15);
  Image image(400, 100);
  text.draw(image, label, {200, 50}, 24, {0, 0, 0, 255}, Align::kCentre, Align::kCentre);
  const InkBox box = ink(image);
  EXPECT_GT(box.pixels, 300);
  EXPECT_GE(box.min_x, 200 - extent.width_px / 2 - 2);
  EXPECT_LE(box.max_x, 200 + extent.width_px / 2 + 2);
  EXPECT_GE(box.min_y, 50 - extent.height_px() / 2 - 1);
  EXPECT_LE(box.max_y, 50 + extent.height_px() / 2 + 1);
  EXPECT_EQ(image.pixel(0, 0), (Rgba8{255, 255, 255, 255}));
  // Antialiased: some grey levels between ink and paper.
  int grey = 0;
  for (std::size_t i = 0; i < image.rgba.size(); i += 4) grey += image.rgba[i] > 40 && image.rgba[i] < 215;
  EXPECT_GT(grey, 50);
}

TEST(Text, RotatedTextRunsUpwards) {
  TextRenderer text;
  Image image(100, 400);
  text.draw(image, "z [mm]", {50, 200}, 30, {0, 0, 0, 255}, Align::kCentre, Align::kCentre, true);
  const InkBox box = ink(image);
  EXPECT_GT(box.max_y - box.min_y, 2 * (box.max_x - box.min_x));
}

TEST(Text, MissingFontIsAClearError) {
  try {
    TextRenderer text("/nonexistent/DejaVuSans.ttf");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("/nonexistent/DejaVuSans.ttf"), std::string::npos);
    EXPECT_NE(what.find("fonts-dejavu-core"), std::string::npos);
  }
}

}  // namespace
}  // namespace sfrscc::render
