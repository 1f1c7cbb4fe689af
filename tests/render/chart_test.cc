// render/chart: the binned bar chart of the validation report, measured from its pixels.
#include <gtest/gtest.h>

#include <stdexcept>

#include "render/chart.h"

namespace sfrscc::render {
namespace {

BinnedChart two_bins() {
  BinnedChart c;
  c.title = "θ";
  c.x_label = "x (°)";
  c.y_label = "fraction";
  c.x_min = 0;
  c.x_max = 2;
  c.series.push_back({"bars", {200, 30, 30, 255}, {1.0, 0.0}, true});
  c.series.push_back({"curve", {0, 0, 0, 255}, {0.5, 0.5}, false});
  return c;
}

TEST(Chart, BarsStandWhereTheirValuesSay) {
  // 400 × 300 px: font 10 px, plot area x 60..380, y 30..260; y axis to 1.2 (steps of 0.2).
  const Image im = draw_binned_chart(two_bins(), 400, 300);
  ASSERT_EQ(im.width, 400);
  ASSERT_EQ(im.height, 300);
  const Rgba8 bar{200, 30, 30, 255}, white{255, 255, 255, 255};
  // The first bin's bar (x 76..204) reaches y = 260 − 230/1.2 = 68; the second bin is empty.
  EXPECT_EQ(im.pixel(140, 200), bar);
  EXPECT_EQ(im.pixel(140, 75), bar);
  EXPECT_EQ(im.pixel(140, 62), white);
  EXPECT_EQ(im.pixel(300, 200), white);
  // The curve at 0.5 crosses the empty bin at y = 260 − 0.5·230/1.2 = 164.
  EXPECT_EQ(im.pixel(300, 164), (Rgba8{0, 0, 0, 255}));
}

TEST(Chart, BadInputIsRefused) {
  BinnedChart c = two_bins();
  c.series[1].value.push_back(0.1);
  EXPECT_THROW(draw_binned_chart(c, 400, 300), std::invalid_argument);
  c = two_bins();
  c.series[0].value[1] = -1;
  EXPECT_THROW(draw_binned_chart(c, 400, 300), std::invalid_argument);
  c = two_bins();
  c.x_max = c.x_min;
  EXPECT_THROW(draw_binned_chart(c, 400, 300), std::invalid_argument);
  EXPECT_THROW(draw_binned_chart(two_bins(), 100, 100), std::invalid_argument);
  EXPECT_THROW(draw_binned_chart(BinnedChart{}, 400, 300), std::invalid_argument);
}

}  // namespace
}  // namespace sfrscc::render
