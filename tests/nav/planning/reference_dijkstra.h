#pragma once

#include <cstdint>
#include <vector>

#include "nav/costmap/costmap.h"

namespace autochair::nav::planning::testing {

// The plain baseline the planner is judged against: Dijkstra's algorithm on the 8-connected
// grid with step lengths 1 and √2 cells, ignoring the cost gradient, never entering a cell of
// cost ≥ kInscribedCost (unknown included), stopping when the goal is settled. Binary heap,
// flat arrays reused between searches: a fair, ordinary implementation, not a strawman.
class ReferenceDijkstra {
 public:
  struct Result {
    bool found = false;
    double length = 0.0;               // m, along cell centres
    std::vector<std::uint32_t> cells;  // start to goal
  };

  Result Search(const costmap::Costmap& map, CellIndex start, CellIndex goal);

 private:
  std::vector<float> dist_;
  std::vector<std::uint32_t> parent_;
  std::vector<std::uint8_t> done_;
  std::vector<std::pair<float, std::uint32_t>> heap_;
};

}  // namespace autochair::nav::planning::testing
