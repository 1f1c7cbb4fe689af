#include "text.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace sfrscc::render {
namespace {

// Decodes UTF-8; a malformed byte becomes U+FFFD.
std::u32string decode_utf8(const std::string& text) {
  std::u32string out;
  for (std::size_t i = 0; i < text.size();) {
    const auto lead = static_cast<unsigned char>(text[i]);
    const int length = lead < 0x80           ? 1
                       : (lead >> 5) == 0x6  ? 2
                       : (lead >> 4) == 0xE  ? 3
                       : (lead >> 3) == 0x1E ? 4
                                             : 0;
    if (length == 0 || i + static_cast<std::size_t>(length) > text.size()) {
      out.push_back(0xFFFD);
      ++i;
      continue;
    }
    char32_t code = length == 1 ? lead : lead & (0x7F >> length);
    bool valid = true;
    for (int k = 1; k < length; ++k) {
      const auto next = static_cast<unsigned char>(text[i + static_cast<std::size_t>(k)]);
      valid = valid && (next & 0xC0) == 0x80;
      code = (code << 6) | (next & 0x3F);
    }
    out.push_back(valid ? code : 0xFFFD);
    i += valid ? static_cast<std::size_t>(length) : 1;
  }
  return out;
}

int align_offset(Align align, int extent) {
  return align == Align::kStart ? 0 : align == Align::kCentre ? extent / 2 : extent;
}

}  // namespace

struct TextRenderer::State {
  FT_Library library = nullptr;
  FT_Face face = nullptr;

  void set_size(int size_px) {
    if (size_px < 1 || FT_Set_Pixel_Sizes(face, 0, static_cast<FT_UInt>(size_px)) != 0) {
      throw std::runtime_error("TextRenderer: cannot set font size " + std::to_string(size_px) + " px");
    }
  }
  int ascent_px() const { return static_cast<int>(face->size->metrics.ascender >> 6); }
  int descent_px() const { return static_cast<int>(-(face->size->metrics.descender >> 6)); }
};

TextRenderer::TextRenderer(const std::filesystem::path& font_file) : state_(std::make_unique<State>()) {
  if (!std::filesystem::is_regular_file(font_file)) {
    throw std::runtime_error("TextRenderer: font file " + font_file.string() +
                             " not found (Debian package fonts-dejavu-core)");
  }
  if (FT_Init_FreeType(&state_->library) != 0)
    throw std::runtime_error("TextRenderer: FreeType does not start");
  if (FT_New_Face(state_->library, font_file.c_str(), 0, &state_->face) != 0) {
    FT_Done_FreeType(state_->library);
    throw std::runtime_error("TextRenderer: FreeType cannot load the font " + font_file.string());
  }
}

TextRenderer::~TextRenderer() {
  FT_Done_Face(state_->face);
  FT_Done_FreeType(state_->library);
}

TextRenderer::Extent TextRenderer::measure(const std::string& utf8, int size_px) {
  State& s = *state_;
  s.set_size(size_px);
  FT_Pos pen = 0;  // 26.6 fixed point
  FT_UInt previous = 0;
  for (const char32_t code : decode_utf8(utf8)) {
    const FT_UInt glyph = FT_Get_Char_Index(s.face, code);
    if (previous != 0 && FT_HAS_KERNING(s.face)) {
      FT_Vector kerning{};
      FT_Get_Kerning(s.face, previous, glyph, FT_KERNING_DEFAULT, &kerning);
      pen += kerning.x;
    }
    if (FT_Load_Glyph(s.face, glyph, FT_LOAD_DEFAULT) == 0) pen += s.face->glyph->advance.x;
    previous = glyph;
  }
  return {static_cast<int>((pen + 32) >> 6), s.ascent_px(), s.descent_px()};
}

void TextRenderer::draw(Image& image, const std::string& utf8, const Eigen::Vector2d& anchor_px, int size_px,
                        Rgba8 colour, Align horizontal, Align vertical, bool rotate_ccw) {
  const Extent extent = measure(utf8, size_px);  // also sets the size
  State& s = *state_;
  // Coverage in the unrotated text box: x from the pen origin, y from the box top (ascent).
  const int margin = size_px;  // room for glyphs overhanging the box
  const int box_w = extent.width_px + 2 * margin;
  const int box_h = extent.height_px() + 2 * margin;
  std::vector<std::uint8_t> coverage(static_cast<std::size_t>(box_w) * static_cast<std::size_t>(box_h), 0);
  FT_Pos pen = 0;
  FT_UInt previous = 0;
  for (const char32_t code : decode_utf8(utf8)) {
    const FT_UInt glyph = FT_Get_Char_Index(s.face, code);
    if (previous != 0 && FT_HAS_KERNING(s.face)) {
      FT_Vector kerning{};
      FT_Get_Kerning(s.face, previous, glyph, FT_KERNING_DEFAULT, &kerning);
      pen += kerning.x;
    }
    previous = glyph;
    if (FT_Load_Glyph(s.face, glyph, FT_LOAD_RENDER) != 0) continue;
    const FT_GlyphSlot slot = s.face->glyph;
    const FT_Bitmap& bitmap = slot->bitmap;
    const int left = margin + static_cast<int>((pen + 32) >> 6) + slot->bitmap_left;
    const int top = margin + extent.ascent_px - slot->bitmap_top;
    for (int row = 0; row < static_cast<int>(bitmap.rows); ++row) {
      for (int col = 0; col < static_cast<int>(bitmap.width); ++col) {
        const int x = left + col, y = top + row;
        if (x < 0 || y < 0 || x >= box_w || y >= box_h) continue;
        std::uint8_t& c = coverage[static_cast<std::size_t>(y) * static_cast<std::size_t>(box_w) +
                                   static_cast<std::size_t>(x)];
        c = std::max(c, bitmap.buffer[row * bitmap.pitch + col]);
      }
    }
    pen += slot->advance.x;
  }

  // Top-left corner of the (possibly rotated) text box in the image.
  const int shown_w = rotate_ccw ? extent.height_px() : extent.width_px;
  const int shown_h = rotate_ccw ? extent.width_px : extent.height_px();
  const int origin_x = static_cast<int>(std::lround(anchor_px.x())) - align_offset(horizontal, shown_w);
  const int origin_y = static_cast<int>(std::lround(anchor_px.y())) - align_offset(vertical, shown_h);
  for (int y = 0; y < box_h; ++y) {
    for (int x = 0; x < box_w; ++x) {
      const std::uint8_t c = coverage[static_cast<std::size_t>(y) * static_cast<std::size_t>(box_w) +
                                      static_cast<std::size_t>(x)];
      if (c == 0) continue;
      // Box coordinates relative to the box's top-left; rotating counter-clockwise maps
      // (bx, by) to (by, width − 1 − bx).
      const int bx = x - margin, by = y - margin;
      const int px = origin_x + (rotate_ccw ? by : bx);
      const int py = origin_y + (rotate_ccw ? extent.width_px - 1 - bx : by);
      if (px < 0 || py < 0 || px >= image.width || py >= image.height) continue;
      const Rgba8 under = image.pixel(px, py);
      const int alpha = c * colour.a / 255;
      const auto mix = [alpha](int from, int to) {
        return static_cast<std::uint8_t>((from * (255 - alpha) + to * alpha + 127) / 255);
      };
      image.set_pixel(px, py,
                      {mix(under.r, colour.r), mix(under.g, colour.g), mix(under.b, colour.b), under.a});
    }
  }
}

}  // namespace sfrscc::render
