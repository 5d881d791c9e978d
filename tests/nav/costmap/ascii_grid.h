#pragma once

// ASCII map fixtures for tests, as in OMPL's 2D tests. The first line of the picture is the TOP
// row of the map (largest y), so the picture looks like the map seen from above:
//
//   const Grid grid = AsciiGrid(
//       "##########\n"
//       "#S.....?.#\n"
//       "#....#..G#\n"
//       "##########\n");
//
// '#' occupied (100), '?' unknown (-1), anything else free (0); letters are markers found with
// FindInAscii (e.g. 'S' start, 'G' goal). Blank lines and a trailing newline are ignored; every
// other line must have the same length.

#include <Eigen/Core>
#include <algorithm>
#include <cassert>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "nav/core/grid.h"
#include "nav/costmap/costmap.h"

namespace autochair::nav::test {

// The picture's lines, top row first.
inline std::vector<std::string_view> AsciiLines(std::string_view picture) {
  std::vector<std::string_view> lines;
  while (!picture.empty()) {
    const std::size_t end = picture.find('\n');
    const std::string_view line = picture.substr(0, end);
    if (!line.empty()) lines.push_back(line);
    if (end == std::string_view::npos) break;
    picture.remove_prefix(end + 1);
  }
  for ([[maybe_unused]] const std::string_view line : lines) {
    assert(line.size() == lines.front().size() && "ragged ASCII map");
  }
  return lines;
}

inline Grid AsciiGrid(std::string_view picture, double resolution = 0.05,
                      const Eigen::Vector2d& origin = Eigen::Vector2d::Zero()) {
  const std::vector<std::string_view> lines = AsciiLines(picture);
  const int height = static_cast<int>(lines.size());
  const int width = height == 0 ? 0 : static_cast<int>(lines.front().size());
  Grid grid(origin, resolution, width, height, kCellFree);
  for (int row = 0; row < height; ++row) {
    for (int x = 0; x < width; ++x) {
      const char c = lines[row][x];
      grid.at({x, height - 1 - row}) = c == '#'   ? kCellOccupied
                                       : c == '?' ? kCellUnknown
                                                  : kCellFree;
    }
  }
  return grid;
}

inline costmap::Costmap AsciiCostmap(std::string_view picture, double resolution = 0.05,
                                     const Eigen::Vector2d& origin = Eigen::Vector2d::Zero()) {
  return costmap::CostmapFromGrid(AsciiGrid(picture, resolution, origin));
}

// The cell of the first occurrence of `marker` in the picture.
inline std::optional<CellIndex> FindInAscii(std::string_view picture, char marker) {
  const std::vector<std::string_view> lines = AsciiLines(picture);
  const int height = static_cast<int>(lines.size());
  for (int row = 0; row < height; ++row) {
    const std::size_t x = lines[row].find(marker);
    if (x != std::string_view::npos) return CellIndex{static_cast<int>(x), height - 1 - row};
  }
  return std::nullopt;
}

// A costmap as a picture, top row first: '#' lethal, 'o' inscribed, '?' unknown, '.' free,
// and a digit 1-9 for graded costs (cost * 10 / 253, rounded up), for readable failures.
inline std::string ToAscii(const costmap::Costmap& map) {
  std::string out;
  for (int y = map.height() - 1; y >= 0; --y) {
    for (int x = 0; x < map.width(); ++x) {
      const costmap::Cost c = map.at({x, y});
      char ch = '.';
      if (c == costmap::kLethalCost)
        ch = '#';
      else if (c == costmap::kInscribedCost)
        ch = 'o';
      else if (c == costmap::kNoInformation)
        ch = '?';
      else if (c > 0)
        ch = static_cast<char>('0' + std::min(9, (c * 10 + 252) / 253));
      out += ch;
    }
    out += '\n';
  }
  return out;
}

}  // namespace autochair::nav::test
