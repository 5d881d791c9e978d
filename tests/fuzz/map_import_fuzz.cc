// Fuzzes map import (POST /api/v1/maps/import): server/api/map_transfer.h ImportMapServer, the
// function the route calls with the request's YAML text and its decoded image bytes (a PGM or
// a PNG). The input is the YAML, one NUL byte, then the image (tests/fuzz/README.md).
//
// An imported grid must also survive what the route and the export do next: its image under
// the same metadata reads back as the same grid (maps/map_server_io.h, ImageFromGrid), and it
// encodes as the PNG a stored map version is.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "maps/gray_image.h"
#include "maps/map_server_io.h"
#include "server/api/map_transfer.h"

namespace maps = autochair::maps;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::size_t nul = input.find('\0');
  const std::string yaml = input.substr(0, nul);
  const std::string image = nul == std::string::npos ? std::string() : input.substr(nul + 1);

  auto grid = autochair::server::api::ImportMapServer(yaml, image, "fuzz");
  if (!grid.ok()) return 0;
  auto meta = maps::ParseMapServerYaml(yaml, "fuzz.yaml");
  if (!meta.ok()) std::abort();  // the import parsed the same text

  const maps::GrayImage back = maps::ImageFromGrid(*grid, *meta);
  if (!(maps::GridFromImage(back, *meta) == *grid)) std::abort();
  auto png = maps::EncodePng(back);
  if (!png.ok()) std::abort();
  auto decoded = maps::DecodePng(*png, "fuzz.png");
  if (!decoded.ok() || !(*decoded == back)) std::abort();
  return 0;
}
