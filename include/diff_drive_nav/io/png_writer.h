/// \file
/// Writing an RGB image as PNG (libpng), for the plan_map tool's picture of a plan.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace diff_drive_nav
{
/// An 8-bit RGB image, row 0 at the top, 3 bytes per pixel.
struct RgbImage
{
  RgbImage(int width, int height) : width(width), height(height), pixels(3u * width * height, 0) {}

  int width;
  int height;
  std::vector<std::uint8_t> pixels;

  /// Sets pixel (x, y), y counted from the top; pixels off the image are ignored.
  void set(int x, int y, std::uint8_t red, std::uint8_t green, std::uint8_t blue);
};

/// Writes the image as an 8-bit RGB PNG.
/// \throws std::invalid_argument naming the file when it cannot be written
void writePng(const std::string& path, const RgbImage& image);

}  // namespace diff_drive_nav
