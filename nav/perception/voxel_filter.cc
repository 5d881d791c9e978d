#include "nav/perception/voxel_filter.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "nav/perception/voxel_key.h"

namespace autochair::nav::perception {
namespace {

constexpr std::uint64_t kEmpty = ~0ull;  // never produced by PackKey (bit 63 is unused)
constexpr std::size_t kMinTable = 1024;  // entries

}  // namespace

void VoxelGrid::Grow(std::size_t capacity) {
  std::vector<Entry> old = std::move(table_);
  std::vector<std::uint32_t> old_used = std::move(used_);
  table_.assign(capacity, Entry{kEmpty, -1});
  shift_ = 64 - std::countr_zero(capacity);
  used_.clear();
  used_.reserve(capacity / 2);
  for (const std::uint32_t h : old_used) FindOrInsert(old[h].key, old[h].voxel);
}

inline __attribute__((always_inline)) int VoxelGrid::FindOrInsert(std::uint64_t key, int next) {
  if (2 * (used_.size() + 1) > table_.size()) Grow(2 * table_.size());
  std::size_t h = HashKey(key, shift_);
  const std::size_t mask = table_.size() - 1;
  const Entry* table = table_.data();
  while (table[h].key != kEmpty) {
    if (table[h].key == key) return table[h].voxel;
    h = (h + 1) & mask;
  }
  table_[h] = Entry{key, next};
  used_.push_back(static_cast<std::uint32_t>(h));
  return -1;
}

LabeledCloud VoxelFilter(const LabeledCloud& cloud, double voxel_size) {
  LabeledCloud out;
  VoxelGrid().Filter(cloud, voxel_size, out);
  return out;
}

void VoxelGrid::Filter(const LabeledCloud& cloud, double voxel_size, LabeledCloud& out) {
  const std::size_t n = cloud.points.size();
  // Organised input puts runs of consecutive points in one voxel; remembering the last key
  // skips most table look-ups, and the table starts small because voxels are far fewer than
  // points (it keeps the size it grew to from call to call).
  if (table_.empty()) Grow(std::bit_ceil(std::max<std::size_t>(kMinTable, n / 4)));
  voxels_.clear();
  voxels_.reserve(n / 4 + 16);
  const float inverse = static_cast<float>(1.0 / voxel_size);
  std::uint64_t last_key = kEmpty;
  int last = -1;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f& p = cloud.points[i];
    if (!p.allFinite()) continue;
    const std::uint64_t key = PackKey(FastGridIndex(p.x(), inverse), FastGridIndex(p.y(), inverse),
                                      FastGridIndex(p.z(), inverse));
    const PointLabel label = cloud.labels[i];
    if (key != last_key) {
      last_key = key;
      last = FindOrInsert(key, static_cast<int>(voxels_.size()));
      if (last < 0) {
        last = static_cast<int>(voxels_.size());
        voxels_.push_back(Voxel{p, 1, label});
        continue;
      }
    }
    Voxel& voxel = voxels_[last];
    if (label == voxel.label) {
      voxel.sum += p;
      ++voxel.count;
    } else if (LabelPriority(label) > LabelPriority(voxel.label)) {
      voxel = Voxel{p, 1, label};  // the centroid is of the winning label's points only
    }
  }
  // Empty again for the next call: only the entries used here.
  for (const std::uint32_t h : used_) table_[h] = Entry{kEmpty, -1};
  used_.clear();
  out.points.resize(voxels_.size());
  out.labels.resize(voxels_.size());
  for (std::size_t v = 0; v < voxels_.size(); ++v) {
    out.points[v] = voxels_[v].sum / static_cast<float>(voxels_[v].count);
    out.labels[v] = voxels_[v].label;
  }
}

}  // namespace autochair::nav::perception
