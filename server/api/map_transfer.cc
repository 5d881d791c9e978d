#include "server/api/map_transfer.h"

#include "nav/costmap/bounds.h"
#include "nav/costmap/zone_layer.h"

namespace autochair::server::api {
namespace {

constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

}  // namespace

nav::Result<std::string> DecodeBase64(const std::string& text) {
  int table[256];
  std::fill(std::begin(table), std::end(table), -1);
  for (int i = 0; i < 64; ++i) table[static_cast<unsigned char>(kAlphabet[i])] = i;
  std::string out;
  out.reserve(text.size() * 3 / 4);
  std::uint32_t acc = 0;
  int bits = 0;
  bool padding = false;
  for (unsigned char c : text) {
    if (c == '=') {
      padding = true;
      continue;
    }
    if (c == ' ' || c == '\n' || c == '\r' || c == '\t') continue;
    if (padding || table[c] < 0) {
      return nav::Status::Error("invalid_argument", "image_base64 is not valid base64");
    }
    acc = (acc << 6) | static_cast<std::uint32_t>(table[c]);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>((acc >> bits) & 0xff);
    }
  }
  return out;
}

std::string EncodeBase64(const std::string& bytes) {
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const std::uint32_t b = (static_cast<unsigned char>(bytes[i]) << 16) |
                            (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                            static_cast<unsigned char>(bytes[i + 2]);
    for (int s = 18; s >= 0; s -= 6) out += kAlphabet[(b >> s) & 63];
  }
  if (i < bytes.size()) {
    std::uint32_t b = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) b |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += kAlphabet[(b >> 18) & 63];
    out += kAlphabet[(b >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(b >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

nav::Result<nav::Grid> ImportMapServer(const std::string& yaml_text, const std::string& image,
                                       const std::string& name) {
  auto meta = maps::ParseMapServerYaml(yaml_text, name + ".yaml");
  if (!meta.ok()) return meta.status();
  auto decoded = maps::DecodeMapImage(image, name + " image");
  if (!decoded.ok()) return decoded.status();
  return maps::GridFromImage(*decoded, *meta);
}

nav::Grid KeepoutMask(const nav::GridGeometry& geometry,
                      const std::vector<maps::ZoneRecord>& zones) {
  std::vector<nav::costmap::Zone> keepout;
  for (const auto& z : zones) {
    if (z.kind == "keep_out") {
      keepout.push_back({nav::costmap::Zone::Kind::kKeepOut, z.polygon, 0.0, z.name});
    }
  }
  nav::costmap::Costmap costs(geometry.origin(), geometry.resolution(), geometry.width(),
                              geometry.height(), nav::costmap::kFreeCost);
  nav::costmap::ZoneLayer layer;
  layer.SetZones(std::move(keepout));
  nav::costmap::Bounds bounds;
  layer.UpdateBounds(nav::Pose2(), bounds);
  layer.UpdateCosts(costs, nav::costmap::CellWindow::All(costs));
  nav::Grid mask(geometry.origin(), geometry.resolution(), geometry.width(), geometry.height(),
                 nav::kCellFree);
  for (std::size_t i = 0; i < mask.cells().size(); ++i) {
    if (costs.costs()[i] == nav::costmap::kLethalCost) mask.cells()[i] = nav::kCellOccupied;
  }
  return mask;
}

nav::Result<ExportedFile> ExportMapFile(const nav::Grid& grid,
                                        const std::vector<maps::ZoneRecord>& zones,
                                        const std::string& file, maps::MapServerMode mode,
                                        bool png) {
  maps::MapServerMetadata meta;
  meta.origin = grid.origin();
  meta.resolution = grid.resolution();
  meta.mode = mode;
  if (file == "map.yaml") {
    meta.image = png ? "map.png" : "map.pgm";
    return ExportedFile{maps::MapServerYaml(meta), "application/yaml"};
  }
  if (file == "map.pgm") {
    return ExportedFile{maps::EncodePgm(maps::ImageFromGrid(grid, meta)),
                        "image/x-portable-graymap"};
  }
  if (file == "map.png") {
    auto bytes = maps::EncodePng(maps::ImageFromGrid(grid, meta));
    if (!bytes.ok()) return bytes.status();
    return ExportedFile{*bytes, "image/png"};
  }
  meta.mode = maps::MapServerMode::kTrinary;
  if (file == "keepout.yaml") {
    meta.image = "keepout.pgm";
    return ExportedFile{maps::MapServerYaml(meta), "application/yaml"};
  }
  if (file == "keepout.pgm") {
    return ExportedFile{maps::EncodePgm(maps::ImageFromGrid(KeepoutMask(grid, zones), meta)),
                        "image/x-portable-graymap"};
  }
  return nav::Status::Error(
      "not_found",
      "no export file '" + file + "' (map.yaml, map.pgm, map.png, keepout.yaml, keepout.pgm)");
}

}  // namespace autochair::server::api
