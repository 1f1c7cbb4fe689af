// A small 2D chart drawn on the CPU into an Image (no GL): grouped bars over equal bins, plus
// optional reference curves through the bin centres. Used by the validation report for the θ
// distributions per axis (issue 7); kept generic so other binned quantities can use it.
#pragma once

#include <string>
#include <vector>

#include "image.h"

namespace sfrscc::render {

struct ChartSeries {
  std::string label;             // legend entry (UTF-8: θ, η are fine with DejaVu Sans)
  Rgba8 colour;
  std::vector<double> value;     // one per bin
  bool bars = true;              // grouped bar; false: a polyline with markers at the bin centres
};

struct BinnedChart {
  std::string title;
  std::string x_label;
  std::string y_label;
  double x_min = 0.0;            // lower edge of the first bin
  double x_max = 1.0;            // upper edge of the last bin
  double x_tick_step = 0.0;      // > 0: a labelled tick every step from x_min; 0: every bin edge
  std::vector<ChartSeries> series;  // every series has the same number of bins (> 0)
};

// Draws the chart (axes, ticks with labels, grid lines, bars, curves, legend, title) into a
// new width_px × height_px image. The y axis starts at 0 and ends at a "nice" value (1, 2 or
// 5 × 10^k steps) above the largest value. Throws std::invalid_argument for no series, series
// of different lengths, a non-finite or negative value, x_max <= x_min, or an image smaller
// than 200 × 150 px; std::runtime_error if the font cannot be loaded (render/text.h).
Image draw_binned_chart(const BinnedChart& chart, int width_px, int height_px);

}  // namespace sfrscc::render
