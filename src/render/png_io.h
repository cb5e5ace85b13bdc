// PNG files through libpng: 8-bit RGB images, rows top-down.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace urplan {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // width * height * 3 bytes, first row at the top
};

// The PNG file's bytes; `level` is zlib's compression level (1 fast ... 9 small).
std::string EncodePng(const Image& image, int level = 1);

// Reads a PNG file as 8-bit RGB (grey, palette and alpha are converted); throws InputError naming
// the file when it is not a PNG.
Image ReadPng(const std::string& path);

}  // namespace urplan
