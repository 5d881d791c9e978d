// PNG encoding and decoding with libpng's simplified API.
#include <png.h>

#include <cstring>

#include "maps/gray_image.h"

namespace autochair::maps {
namespace {

// Larger images are refused before allocating: a corrupt header must not exhaust memory.
constexpr long long kMaxPngPixels = 1LL << 28;

}  // namespace

bool LooksLikePng(std::string_view bytes) {
  static constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  return bytes.size() >= 8 && std::memcmp(bytes.data(), kSignature, 8) == 0;
}

nav::Result<GrayImage> DecodePng(std::string_view bytes, const std::string& name) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&png, bytes.data(), bytes.size())) {
    return nav::Status::Error("bad_map_image",
                              name + ": not a readable PNG (" + std::string(png.message) + ")");
  }
  if (static_cast<long long>(png.width) * png.height > kMaxPngPixels) {
    png_image_free(&png);
    return nav::Status::Error("bad_map_image", name + ": PNG too large");
  }
  png.format = PNG_FORMAT_GRAY;
  GrayImage image;
  image.width = static_cast<int>(png.width);
  image.height = static_cast<int>(png.height);
  image.pixels.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, image.pixels.data(), 0, nullptr)) {
    return nav::Status::Error("bad_map_image",
                              name + ": bad PNG data (" + std::string(png.message) + ")");
  }
  return image;
}

nav::Result<std::string> EncodePng(const GrayImage& image) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_GRAY;
  png_alloc_size_t size = 0;
  // First call sizes the buffer, the second writes it.
  if (!png_image_write_to_memory(&png, nullptr, &size, 0, image.pixels.data(), 0, nullptr)) {
    return nav::Status::Error("map_write_failed", "cannot encode PNG: " + std::string(png.message));
  }
  std::string out(size, '\0');
  if (!png_image_write_to_memory(&png, out.data(), &size, 0, image.pixels.data(), 0, nullptr)) {
    return nav::Status::Error("map_write_failed", "cannot encode PNG: " + std::string(png.message));
  }
  out.resize(size);
  return out;
}

}  // namespace autochair::maps
