#include "image.h"

#include <png.h>

#include <stdexcept>
#include <string>
#include <system_error>

namespace sfrscc::render {

Image::Image(int width_px, int height_px, Rgba8 fill) : width(width_px), height(height_px) {
  if (width_px < 0 || height_px < 0) throw std::invalid_argument("Image: negative size");
  rgba.resize(static_cast<std::size_t>(width_px) * static_cast<std::size_t>(height_px) * 4);
  for (std::size_t i = 0; i < rgba.size(); i += 4) {
    rgba[i] = fill.r;
    rgba[i + 1] = fill.g;
    rgba[i + 2] = fill.b;
    rgba[i + 3] = fill.a;
  }
}

Rgba8 Image::pixel(int x, int y) const {
  if (x < 0 || y < 0 || x >= width || y >= height) throw std::out_of_range("Image::pixel outside the image");
  const std::size_t i =
      (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 4;
  return {rgba[i], rgba[i + 1], rgba[i + 2], rgba[i + 3]};
}

void Image::set_pixel(int x, int y, Rgba8 colour) {
  if (x < 0 || y < 0 || x >= width || y >= height)
    throw std::out_of_range("Image::set_pixel outside the image");
  const std::size_t i =
      (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 4;
  rgba[i] = colour.r;
  rgba[i + 1] = colour.g;
  rgba[i + 2] = colour.b;
  rgba[i + 3] = colour.a;
}

void write_png(const std::filesystem::path& path, const Image& image) {
  if (image.empty() || image.rgba.size() != static_cast<std::size_t>(image.width) * image.height * 4) {
    throw std::invalid_argument("write_png: empty or inconsistent image for " + path.string());
  }
  std::filesystem::path partial = path;
  partial += ".part";
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGBA;
  // Speed over size (zlib's fast level): images are written while a cast runs.
  png.flags = PNG_IMAGE_FLAG_FAST;
  // The simplified libpng API: no setjmp/longjmp through C++ frames.
  if (!png_image_write_to_file(&png, partial.c_str(), 0, image.rgba.data(), 0, nullptr)) {
    const std::string message = png.message;
    std::error_code ignored;
    std::filesystem::remove(partial, ignored);
    throw std::runtime_error("write_png " + path.string() + ": " + message);
  }
  std::error_code error;
  std::filesystem::rename(partial, path, error);
  if (error) {
    std::error_code ignored;
    std::filesystem::remove(partial, ignored);
    throw std::runtime_error("write_png: cannot rename " + partial.string() + " to " + path.string());
  }
}

Image read_png(const std::filesystem::path& path) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str())) {
    throw std::runtime_error("read_png " + path.string() + ": " + png.message);
  }
  png.format = PNG_FORMAT_RGBA;
  Image image(static_cast<int>(png.width), static_cast<int>(png.height));
  if (!png_image_finish_read(&png, nullptr, image.rgba.data(), 0, nullptr)) {
    const std::string message = png.message;
    png_image_free(&png);
    throw std::runtime_error("read_png " + path.string() + ": " + message);
  }
  return image;
}

}  // namespace sfrscc::render
