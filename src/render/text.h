// Antialiased text with FreeType, blended into an Image on the CPU (after the GL read-back,
// so the labels are exact and identical from frame to frame).
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "image.h"

namespace sfrscc::render {

// DejaVu Sans from Debian's fonts-dejavu-core: it has the Greek letters (η, θ, ρ) we print.
inline const std::filesystem::path kDefaultFontFile = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

enum class Align { kStart, kCentre, kEnd };

class TextRenderer {
 public:
  // Throws std::runtime_error naming the file (and the Debian package) if it is missing or
  // FreeType cannot load it.
  explicit TextRenderer(const std::filesystem::path& font_file = kDefaultFontFile);
  ~TextRenderer();
  TextRenderer(const TextRenderer&) = delete;
  TextRenderer& operator=(const TextRenderer&) = delete;

  // The text box: the pen advance of the whole string, and the font's ascent and descent.
  struct Extent {
    int width_px = 0;
    int ascent_px = 0;
    int descent_px = 0;
    int height_px() const { return ascent_px + descent_px; }
  };
  Extent measure(const std::string& utf8, int size_px);

  // Draws UTF-8 text so that its box is aligned at `anchor_px` (kStart = left / top edge of the
  // box at the anchor, kCentre = centred, kEnd = right / bottom edge). With `rotate_ccw` the text
  // runs bottom to top (an axis label at the left of a plot); the alignment then applies to the
  // rotated box.
  void draw(Image& image, const std::string& utf8, const Eigen::Vector2d& anchor_px, int size_px,
            Rgba8 colour, Align horizontal = Align::kStart, Align vertical = Align::kStart,
            bool rotate_ccw = false);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace sfrscc::render
