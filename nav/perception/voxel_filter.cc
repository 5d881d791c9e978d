#include "nav/perception/voxel_filter.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "nav/perception/voxel_key.h"

namespace autochair::nav::perception {
namespace {

// GridIndex without the libm floor call: truncation corrected for negative values, exact
// wherever the float is below 2^30 in magnitude (and the same as GridIndex beyond that).
std::int64_t FastGridIndex(float value, float inverse_size) {
  const float x = value * inverse_size;
  if (!(std::abs(x) < 1073741824.0f)) return GridIndex(value, inverse_size);
  const std::int64_t t = static_cast<std::int64_t>(x);
  return t - (static_cast<float>(t) > x ? 1 : 0);
}

constexpr std::uint64_t kEmpty = ~0ull;  // never produced by PackKey (bit 63 is unused)

struct Voxel {
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  int count = 0;
  PointLabel label = PointLabel::kIgnored;
};

// Open addressing with linear probing, kept at most half full.
class VoxelTable {
 public:
  explicit VoxelTable(std::size_t expected) {
    Resize(std::bit_ceil(std::max<std::size_t>(1024, 2 * expected)));
  }

  // The voxel index of `key`, or -1 after inserting it as voxel `next`.
  inline __attribute__((always_inline)) int FindOrInsert(std::uint64_t key, int next) {
    if (2 * (size_ + 1) > keys_.size()) Grow();
    std::size_t h = HashKey(key, shift_);
    const std::size_t mask = keys_.size() - 1;
    while (keys_[h] != kEmpty) {
      if (keys_[h] == key) return slots_[h];
      h = (h + 1) & mask;
    }
    keys_[h] = key;
    slots_[h] = next;
    ++size_;
    return -1;
  }

 private:
  void Resize(std::size_t capacity) {
    keys_.assign(capacity, kEmpty);
    slots_.assign(capacity, -1);
    shift_ = 64 - std::countr_zero(capacity);
    size_ = 0;
  }
  void Grow() {
    std::vector<std::uint64_t> keys = std::move(keys_);
    std::vector<int> slots = std::move(slots_);
    Resize(2 * keys.size());
    for (std::size_t i = 0; i < keys.size(); ++i) {
      if (keys[i] != kEmpty) FindOrInsert(keys[i], slots[i]);
    }
  }

  std::vector<std::uint64_t> keys_;
  std::vector<int> slots_;
  int shift_ = 0;
  std::size_t size_ = 0;
};

}  // namespace

LabeledCloud VoxelFilter(const LabeledCloud& cloud, double voxel_size) {
  const std::size_t n = cloud.points.size();
  // Organised input puts runs of consecutive points in one voxel; remembering the last key
  // skips most table look-ups, and the table starts small because voxels are far fewer than
  // points.
  VoxelTable table(n / 8);
  std::vector<Voxel> voxels;
  voxels.reserve(n / 4 + 16);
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
      last = table.FindOrInsert(key, static_cast<int>(voxels.size()));
      if (last < 0) {
        last = static_cast<int>(voxels.size());
        voxels.push_back(Voxel{p, 1, label});
        continue;
      }
    }
    Voxel& voxel = voxels[last];
    if (label == voxel.label) {
      voxel.sum += p;
      ++voxel.count;
    } else if (LabelPriority(label) > LabelPriority(voxel.label)) {
      voxel = Voxel{p, 1, label};  // the centroid is of the winning label's points only
    }
  }
  LabeledCloud out;
  out.points.reserve(voxels.size());
  out.labels.reserve(voxels.size());
  for (const Voxel& voxel : voxels) {
    out.points.push_back(voxel.sum / static_cast<float>(voxel.count));
    out.labels.push_back(voxel.label);
  }
  return out;
}

}  // namespace autochair::nav::perception
