#include "diff_drive_nav/io/png_writer.h"

#include <png.h>

#include <cstdio>
#include <memory>
#include <stdexcept>

namespace diff_drive_nav
{
void RgbImage::set(int x, int y, std::uint8_t red, std::uint8_t green, std::uint8_t blue)
{
  if (x < 0 || y < 0 || x >= width || y >= height)
    return;
  std::uint8_t* pixel = &pixels[3u * (static_cast<unsigned>(y) * width + x)];
  pixel[0] = red;
  pixel[1] = green;
  pixel[2] = blue;
}

namespace
{
struct FileCloser
{
  void operator()(std::FILE* file) const { std::fclose(file); }
};
}  // namespace

void writePng(const std::string& path, const RgbImage& image)
{
  const std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "wb"));
  if (!file)
    throw std::invalid_argument(path + ": cannot open the file for writing");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info)
  {
    png_destroy_write_struct(&png, nullptr);
    throw std::runtime_error(path + ": libpng could not allocate its structures");
  }
  // libpng reports errors by longjmp; nothing with a destructor is created below this point.
  if (setjmp(png_jmpbuf(png)))
  {
    png_destroy_write_struct(&png, &info);
    throw std::invalid_argument(path + ": writing the PNG failed");
  }
  png_init_io(png, file.get());
  png_set_IHDR(png, info, image.width, image.height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int row = 0; row < image.height; ++row)
    png_write_row(png, &image.pixels[3u * static_cast<unsigned>(row) * image.width]);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
}

}  // namespace diff_drive_nav
