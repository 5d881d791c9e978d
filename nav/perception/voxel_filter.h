#pragma once

#include <cstdint>
#include <vector>

#include "nav/perception/perception_types.h"

namespace autochair::nav::perception {

// Step 2: one point per occupied voxel of edge `voxel_size` (m): the centroid of the voxel's
// points of its strongest label (obstacle > drop-off > ground > ignored), so a voxel where a
// wall meets the floor stays an obstacle and its point lies on the wall. Voxels are found by
// hashing their integer keys in a flat open-addressing table, one pass, no sorting; the output
// keeps the order in which voxels were first met, so it is deterministic. Non-finite points are
// dropped.
LabeledCloud VoxelFilter(const LabeledCloud& cloud, double voxel_size);

// VoxelFilter for a stream of frames: keeps its hash table and voxel list between calls (the
// table is cleared entry by entry, not as a whole). Same results as VoxelFilter.
class VoxelGrid {
 public:
  // Writes the filtered cloud into `out` (its buffers reused).
  void Filter(const LabeledCloud& cloud, double voxel_size, LabeledCloud& out);

 private:
  struct Voxel {
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    int count = 0;
    PointLabel label = PointLabel::kIgnored;
  };
  // Open addressing with linear probing, kept at most half full; key and voxel index side by
  // side so a probe touches one cache line.
  struct Entry {
    std::uint64_t key;
    int voxel;
  };

  // The voxel index of `key`, or -1 after inserting it as voxel `next`.
  int FindOrInsert(std::uint64_t key, int next);
  void Grow(std::size_t capacity);

  std::vector<Entry> table_;
  std::vector<std::uint32_t> used_;  // table positions in use, to clear them after a call
  int shift_ = 0;
  std::vector<Voxel> voxels_;
};

// Rank of a label when several share a voxel or a cell: the more dangerous one wins.
constexpr int LabelPriority(PointLabel label) {
  switch (label) {
    case PointLabel::kObstacle:
      return 3;
    case PointLabel::kDropOff:
      return 2;
    case PointLabel::kGround:
      return 1;
    case PointLabel::kIgnored:
      return 0;
  }
  return 0;
}

}  // namespace autochair::nav::perception
