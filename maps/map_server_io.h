#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "maps/gray_image.h"
#include "nav/core/grid.h"
#include "nav/core/status.h"

namespace autochair::maps {

// ROS map_server maps: a YAML metadata file naming a PGM (P5 binary or P2 ASCII) or PNG image.
// Errors are typed, and their messages name the file and the field:
//   file_not_found     the YAML or the image does not exist or cannot be read
//   bad_map_yaml       the YAML does not parse, or is not a mapping
//   missing_map_field  a required key (image, resolution, origin, negate, occupied_thresh,
//                      free_thresh) is absent
//   bad_map_field      a key has the wrong type or an out-of-range value
//   unsupported_map    valid map_server input we do not handle (a rotated origin)
//   bad_map_image      a bad PGM header, truncated pixel data, or an unreadable PNG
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

// Parses and checks the YAML metadata (not the image); `name` is used in error messages.
nav::Result<MapServerMetadata> ParseMapServerYaml(const std::string& text, const std::string& name);
nav::Result<MapServerMetadata> ReadMapServerYaml(const std::string& yaml_path);
// The YAML text map_server reads for `meta` (every key, the mode included).
std::string MapServerYaml(const MapServerMetadata& meta);

// Decodes a PGM (P5, or P2 ASCII); samples with maxval != 255 are scaled to 0..255.
// `name` is used in error messages.
nav::Result<GrayImage> DecodePgm(std::string_view bytes, const std::string& name);

// Decodes a map image, PGM or PNG by its signature.
nav::Result<GrayImage> DecodeMapImage(std::string_view bytes, const std::string& name);
// A binary (P5) PGM of the image.
std::string EncodePgm(const GrayImage& image);

// A pixel's occupancy value (-1 unknown, 0..100) under map_server's rules for `meta`.
std::int8_t PixelToOccupancy(std::uint8_t pixel, const MapServerMetadata& meta);

// The grid an image stands for under `meta` (the image's top row is the grid's last row).
nav::Grid GridFromImage(const GrayImage& image, const MapServerMetadata& meta);
// The image that reads back as `grid` under `meta`: for each value the pixel map_server's
// rules turn into exactly that value, preferring map_saver's 254 (free), 0 (occupied) and
// 205 (unknown). So GridFromImage(ImageFromGrid(g, m), m) == g for every value the mode can
// hold: trinary -1/0/100, raw 0..100 and unknown, scale 0..100 (scale has no unknown; an
// unknown cell is written as the nearest graded value). A real trinary map_server image
// reads back pixel for pixel.
GrayImage ImageFromGrid(const nav::Grid& grid, const MapServerMetadata& meta);

// Which image format SaveMapServerMap writes.
enum class MapImageFormat { kPgm, kPng };

// Loads a map_server map into a Grid. The image's first row is the top of the map, so it
// becomes the grid's last row (row 0 is the bottom row).
nav::Result<nav::Grid> LoadMapServerMap(const std::string& yaml_path);

// Saves `grid` as `yaml_path` plus an image beside it with the same stem and ".pgm" (or
// ".png"), in map_saver's trinary form (0..25 free → 254, ≥ 65 occupied → 0, anything else → 205;
// the YAML says occupied_thresh 0.65, free_thresh 0.196). Each file is written to a temporary name
// and renamed, image first, so a reader never sees half a file or a YAML naming a missing image.
nav::Status SaveMapServerMap(const nav::Grid& grid, const std::string& yaml_path);
// As above with the metadata's mode, negate and thresholds (its image and origin are
// ignored: the image is named after the YAML, the origin is the grid's) and a chosen format.
nav::Status SaveMapServerMap(const nav::Grid& grid, const std::string& yaml_path,
                             const MapServerMetadata& meta, MapImageFormat format);

}  // namespace autochair::maps
