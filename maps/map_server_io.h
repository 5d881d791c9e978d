#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "nav/core/grid.h"
#include "nav/core/status.h"

namespace autochair::maps {

// ROS map_server maps: a YAML metadata file naming a PGM image (P5 binary or P2 ASCII).
// Errors are typed, and their messages name the file and the field:
//   file_not_found     the YAML or the image does not exist or cannot be read
//   bad_map_yaml       the YAML does not parse, or is not a mapping
//   missing_map_field  a required key (image, resolution, origin, negate, occupied_thresh,
//                      free_thresh) is absent
//   bad_map_field      a key has the wrong type or an out-of-range value
//   unsupported_map    valid map_server input we do not handle (a rotated origin, a PNG image)
//   bad_map_image      a bad PGM header, or truncated pixel data
//   map_write_failed   saving could not write or rename a file

// How map_server turns a pixel into an occupancy value.
enum class MapServerMode {
  kTrinary,  // occupied (100), free (0) or unknown (-1) by the two thresholds
  kScale,    // as trinary, but between the thresholds a graded 1..99
  kRaw,      // the pixel value itself (0..100; anything else reads as unknown)
};

// The YAML file's contents. `image` is as written (relative to the YAML's folder unless
// absolute).
struct MapServerMetadata {
  std::string image;
  double resolution = 0.05;                          // m per cell
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  // lower-left corner of cell (0,0), m
  bool negate = false;                               // true: black is free, white occupied
  double occupied_thresh = 0.65;                     // occupancy probability above: occupied
  double free_thresh = 0.196;                        // occupancy probability below: free
  MapServerMode mode = MapServerMode::kTrinary;
};

// An 8-bit grey image, rows top to bottom as stored in the file.
struct GrayImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  // width * height, row-major from the top row
};

// Parses and checks the YAML metadata (not the image).
nav::Result<MapServerMetadata> ReadMapServerYaml(const std::string& yaml_path);

// Decodes a PGM (P5, or P2 ASCII); samples with maxval != 255 are scaled to 0..255.
// `name` is used in error messages.
nav::Result<GrayImage> DecodePgm(std::string_view bytes, const std::string& name);

// A pixel's occupancy value (-1 unknown, 0..100) under map_server's rules for `meta`.
std::int8_t PixelToOccupancy(std::uint8_t pixel, const MapServerMetadata& meta);

// Loads a map_server map into a Grid. The image's first row is the top of the map, so it
// becomes the grid's last row (row 0 is the bottom row).
nav::Result<nav::Grid> LoadMapServerMap(const std::string& yaml_path);

// Saves `grid` as `yaml_path` plus an image beside it with the same stem and ".pgm", in
// map_saver's trinary form (0..25 free → 254, ≥ 65 occupied → 0, anything else → 205; the YAML
// says occupied_thresh 0.65, free_thresh 0.196). Each file is written to a temporary name and
// renamed, image first, so a reader never sees half a file or a YAML naming a missing image.
nav::Status SaveMapServerMap(const nav::Grid& grid, const std::string& yaml_path);

}  // namespace autochair::maps
