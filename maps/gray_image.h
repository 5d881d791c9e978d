#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "nav/core/status.h"

namespace autochair::maps {

// An 8-bit grey image, rows top to bottom as stored in the file.
struct GrayImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  // width * height, row-major from the top row

  friend bool operator==(const GrayImage&, const GrayImage&) = default;
};

// PNG through libpng: any PNG decodes to 8-bit grey (colour is converted, alpha dropped);
// encoding writes 8-bit grey. Errors: bad_map_image naming `name`.
nav::Result<GrayImage> DecodePng(std::string_view bytes, const std::string& name);
nav::Result<std::string> EncodePng(const GrayImage& image);
// True when the bytes start with the PNG signature.
bool LooksLikePng(std::string_view bytes);

}  // namespace autochair::maps
