#include "chart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "text.h"

namespace sfrscc::render {

namespace {

constexpr Rgba8 kBlack{0, 0, 0, 255};
constexpr Rgba8 kGrid{220, 220, 220, 255};

void fill_rect(Image& im, int x0, int y0, int x1, int y1, Rgba8 c) {
  x0 = std::max(x0, 0), y0 = std::max(y0, 0);
  x1 = std::min(x1, im.width), y1 = std::min(y1, im.height);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) im.set_pixel(x, y, c);
}

// A line of width `width_px`: every pixel whose centre lies within width/2 of the segment.
void draw_line(Image& im, double ax, double ay, double bx, double by, double width_px, Rgba8 c) {
  const double h = 0.5 * width_px;
  const int x0 = std::max(0, int(std::floor(std::min(ax, bx) - h)));
  const int x1 = std::min(im.width - 1, int(std::ceil(std::max(ax, bx) + h)));
  const int y0 = std::max(0, int(std::floor(std::min(ay, by) - h)));
  const int y1 = std::min(im.height - 1, int(std::ceil(std::max(ay, by) + h)));
  const double dx = bx - ax, dy = by - ay, len2 = dx * dx + dy * dy;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const double px = x + 0.5 - ax, py = y + 0.5 - ay;
      const double t = len2 > 0 ? std::clamp((px * dx + py * dy) / len2, 0.0, 1.0) : 0.0;
      const double ex = px - t * dx, ey = py - t * dy;
      if (ex * ex + ey * ey <= h * h) im.set_pixel(x, y, c);
    }
}

// 1, 2 or 5 × 10^k, the smallest such step with at most `ticks` steps up to `max`.
double nice_step(double max, int ticks) {
  const double raw = max / ticks;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw * (1 - 1e-12)) return m * mag;
  return 10 * mag;
}

std::string format_tick(double v, double step) {
  // As many decimals as the step needs (0.05 -> 2), none for whole steps.
  const int decimals = step >= 1 ? 0 : int(std::ceil(-std::log10(step) - 1e-9));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

}  // namespace

Image draw_binned_chart(const BinnedChart& chart, int width_px, int height_px) {
  if (chart.series.empty()) throw std::invalid_argument("chart: no series");
  const size_t bins = chart.series.front().value.size();
  if (bins == 0) throw std::invalid_argument("chart: series without values");
  for (const auto& s : chart.series) {
    if (s.value.size() != bins) throw std::invalid_argument("chart: series '" + s.label + "' has a different bin count");
    for (double v : s.value)
      if (!std::isfinite(v) || v < 0) throw std::invalid_argument("chart: series '" + s.label + "' has a negative or non-finite value");
  }
  if (!(chart.x_max > chart.x_min)) throw std::invalid_argument("chart: x_max must exceed x_min");
  if (width_px < 200 || height_px < 150) throw std::invalid_argument("chart: image smaller than 200 x 150 px");

  Image im(width_px, height_px);
  TextRenderer text;
  const int font = std::max(10, std::min(width_px, height_px) / 40);
  // Plot area in pixels (y down): room for the y tick labels and label at the left, the x tick
  // labels and label below, the title above.
  const int left = 6 * font, right = width_px - 2 * font;
  const int top = 3 * font, bottom = height_px - 4 * font;
  const double w = right - left, h = bottom - top;

  double y_max_value = 0;
  for (const auto& s : chart.series)
    for (double v : s.value) y_max_value = std::max(y_max_value, v);
  const double y_step = y_max_value > 0 ? nice_step(y_max_value * 1.05, 6) : 0.2;
  const double y_max = y_max_value > 0 ? std::ceil(y_max_value * 1.05 / y_step - 1e-9) * y_step : 1.0;
  auto px_x = [&](double x) { return left + (x - chart.x_min) / (chart.x_max - chart.x_min) * w; };
  auto px_y = [&](double y) { return bottom - y / y_max * h; };

  // Grid and y ticks.
  for (int k = 0; k * y_step <= y_max * (1 + 1e-9); ++k) {
    const double y = px_y(k * y_step);
    draw_line(im, left, y, right, y, 1.0, kGrid);
    draw_line(im, left - font / 3.0, y, left, y, 1.5, kBlack);
    text.draw(im, format_tick(k * y_step, y_step), {left - font / 2.0, y}, font, kBlack, Align::kEnd, Align::kCentre);
  }
  // x ticks: at every bin edge, or every x_tick_step.
  const double bin_w = (chart.x_max - chart.x_min) / double(bins);
  const double x_step = chart.x_tick_step > 0 ? chart.x_tick_step : bin_w;
  for (int k = 0; chart.x_min + k * x_step <= chart.x_max * (1 + 1e-9) + 1e-12; ++k) {
    const double xv = chart.x_min + k * x_step;
    const double x = px_x(xv);
    draw_line(im, x, bottom, x, bottom + font / 3.0, 1.5, kBlack);
    text.draw(im, format_tick(xv, x_step), {x, bottom + font / 2.0}, font, kBlack, Align::kCentre, Align::kStart);
  }

  // Bars: the bar series share each bin, with a small gap at both sides of the group.
  std::vector<const ChartSeries*> bar_series;
  for (const auto& s : chart.series)
    if (s.bars) bar_series.push_back(&s);
  const double group_px = w / double(bins) * 0.8;
  for (size_t b = 0; b < bins; ++b) {
    const double x0 = px_x(chart.x_min + b * bin_w) + 0.1 * w / double(bins);
    for (size_t k = 0; k < bar_series.size(); ++k) {
      const double bw = group_px / double(bar_series.size());
      const double v = bar_series[k]->value[b];
      fill_rect(im, int(std::lround(x0 + k * bw)), int(std::lround(px_y(v))), int(std::lround(x0 + (k + 1) * bw)), bottom,
                bar_series[k]->colour);
    }
  }
  // Curves through the bin centres, with square markers.
  const double line_w = std::max(2.0, font / 6.0);
  for (const auto& s : chart.series) {
    if (s.bars) continue;
    for (size_t b = 0; b < bins; ++b) {
      const double x = px_x(chart.x_min + (b + 0.5) * bin_w), y = px_y(s.value[b]);
      if (b + 1 < bins)
        draw_line(im, x, y, px_x(chart.x_min + (b + 1.5) * bin_w), px_y(s.value[b + 1]), line_w, s.colour);
      const int m = int(std::lround(1.5 * line_w));
      fill_rect(im, int(x) - m, int(y) - m, int(x) + m + 1, int(y) + m + 1, s.colour);
    }
  }
  // Axes on top of the bars.
  draw_line(im, left, bottom, right, bottom, 2.0, kBlack);
  draw_line(im, left, top, left, bottom, 2.0, kBlack);

  // Labels and title.
  text.draw(im, chart.x_label, {0.5 * (left + right), double(height_px) - font / 2.0}, font, kBlack, Align::kCentre, Align::kEnd);
  text.draw(im, chart.y_label, {font / 2.0, 0.5 * (top + bottom)}, font, kBlack, Align::kStart, Align::kCentre, true);
  text.draw(im, chart.title, {0.5 * (left + right), font / 2.0}, int(font * 1.2), kBlack, Align::kCentre, Align::kStart);

  // Legend: top right inside the plot area, one swatch and label per series, on white.
  int legend_w = 0;
  for (const auto& s : chart.series) legend_w = std::max(legend_w, text.measure(s.label, font).width_px);
  const int row = int(font * 1.5), sw = font * 2;
  const int lx1 = right - font / 2, lx0 = lx1 - (legend_w + sw + font * 2);
  const int ly0 = top + font / 2, ly1 = ly0 + row * int(chart.series.size()) + font / 2;
  fill_rect(im, lx0, ly0, lx1, ly1, {255, 255, 255, 255});
  draw_line(im, lx0, ly0, lx1, ly0, 1.0, kBlack);
  draw_line(im, lx0, ly1, lx1, ly1, 1.0, kBlack);
  draw_line(im, lx0, ly0, lx0, ly1, 1.0, kBlack);
  draw_line(im, lx1, ly0, lx1, ly1, 1.0, kBlack);
  for (size_t k = 0; k < chart.series.size(); ++k) {
    const auto& s = chart.series[k];
    const double cy = ly0 + font / 2.0 + row * (k + 0.5);
    const int sx = lx0 + font / 2;
    if (s.bars) fill_rect(im, sx, int(cy - font / 2.5), sx + sw, int(cy + font / 2.5), s.colour);
    else draw_line(im, sx, cy, sx + sw, cy, line_w, s.colour);
    text.draw(im, s.label, {double(sx + sw + font / 2), cy}, font, kBlack, Align::kStart, Align::kCentre);
  }
  return im;
}

}  // namespace sfrscc::render
