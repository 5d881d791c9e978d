#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

namespace autochair::nav::planning {

// A search node: f = g + heuristic, g the cost so far, index the cell (or block).
struct SearchNode {
  float f;
  float g;
  std::uint32_t index;
};

// The open list of a best-first search: a binary min-heap by f that prefers the deeper node
// (larger g) on ties; stale entries are skipped by the caller (lazy deletion).
class SearchHeap {
 public:
  void clear() { heap_.clear(); }
  bool empty() const { return heap_.empty(); }
  void Push(float f, float g, std::uint32_t index) {
    heap_.push_back({f, g, index});
    std::push_heap(heap_.begin(), heap_.end(), Later);
  }
  SearchNode Pop() {
    std::pop_heap(heap_.begin(), heap_.end(), Later);
    const SearchNode n = heap_.back();
    heap_.pop_back();
    return n;
  }

 private:
  static bool Later(const SearchNode& a, const SearchNode& b) {
    return a.f > b.f || (a.f == b.f && a.g < b.g);
  }
  std::vector<SearchNode> heap_;
};

// Open/closed marks per index for one search at a time, forgotten in O(1) by a generation
// stamp instead of clearing the array.
class SearchMarks {
 public:
  // Starts a search over `size` indices. Returns true when the stamps started over (new size,
  // or the generation wrapped), so that arrays stamped with generation() must be reset too.
  bool Begin(std::size_t size) {
    const bool fresh = stamp_.size() != size;
    if (fresh) stamp_.assign(size, 0);
    const bool reset = fresh || ++generation_ >= (1u << 30);
    if (reset) {
      std::fill(stamp_.begin(), stamp_.end(), 0u);
      generation_ = 1;
    }
    return reset;
  }
  bool IsOpen(std::uint32_t i) const { return stamp_[i] == 2 * generation_; }
  bool IsClosed(std::uint32_t i) const { return stamp_[i] == 2 * generation_ + 1; }
  void Open(std::uint32_t i) { stamp_[i] = 2 * generation_; }
  void Close(std::uint32_t i) { stamp_[i] = 2 * generation_ + 1; }
  std::uint32_t generation() const { return generation_; }

 private:
  std::vector<std::uint32_t> stamp_;
  std::uint32_t generation_ = 0;
};

}  // namespace autochair::nav::planning
