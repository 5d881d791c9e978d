#pragma once

#include <string>
#include <vector>

#include "maps/map_server_io.h"
#include "maps/map_store.h"
#include "nav/core/grid.h"
#include "nav/core/status.h"

namespace autochair::server::api {

// Standard base64 (RFC 4648, padding optional, whitespace ignored); invalid_argument on bad
// characters.
nav::Result<std::string> DecodeBase64(const std::string& text);
std::string EncodeBase64(const std::string& bytes);

// A map_server map given as its YAML text and image bytes (PGM or PNG) -> grid.
nav::Result<nav::Grid> ImportMapServer(const std::string& yaml_text, const std::string& image,
                                       const std::string& name);

// One exported file: its bytes and content type.
struct ExportedFile {
  std::string bytes;
  std::string content_type;
};
// Files of a map version: "map.yaml" (naming map.pgm, or map.png with png = true),
// "map.pgm", "map.png" in `mode`; "keepout.yaml" and "keepout.pgm", the Nav2 keepout filter
// mask of the keep-out zones (occupied inside, free elsewhere, trinary).
nav::Result<ExportedFile> ExportMapFile(const nav::Grid& grid,
                                        const std::vector<maps::ZoneRecord>& zones,
                                        const std::string& file, maps::MapServerMode mode,
                                        bool png);
// The keep-out mask itself: a grid with the map's geometry, occupied in every cell a keep-out
// zone covers (as the costmap's zone layer rasterizes it), free elsewhere.
nav::Grid KeepoutMask(const nav::GridGeometry& geometry,
                      const std::vector<maps::ZoneRecord>& zones);

}  // namespace autochair::server::api
