#include "nav/perception/obstacle_memory.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <string>

#include "nav/perception/obstacle_memory_tree.h"

namespace autochair::nav::perception {

namespace {

using octomap::OcTreeKey;

// Voxel keys packed into one integer, x major, so sorting groups neighbours for the octree.
std::uint64_t Pack(const OcTreeKey& k) {
  return (std::uint64_t{k[0]} << 32) | (std::uint64_t{k[1]} << 16) | std::uint64_t{k[2]};
}
OcTreeKey Unpack(std::uint64_t p) {
  return OcTreeKey(static_cast<octomap::key_type>(p >> 32),
                   static_cast<octomap::key_type>((p >> 16) & 0xffff),
                   static_cast<octomap::key_type>(p & 0xffff));
}

void SortUnique(std::vector<std::uint64_t>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

// The scratch grid spans the window plus a voxel of slack on each side, per axis.
int WindowCells(const ObstacleMemoryOptions& o) {
  return 2 * static_cast<int>(std::ceil(o.window_half_size / o.resolution)) + 3;
}
int BandCells(const ObstacleMemoryOptions& o) {
  return static_cast<int>(std::ceil((o.z_max - o.z_min) / o.resolution)) + 2;
}

// The scratch grid is at most this many voxels (4 bytes each).
constexpr double kMaxScratchVoxels = 32e6;

}  // namespace

Status ObstacleMemoryOptions::Validate() const {
  if (z_min >= z_max) return Status::Error("invalid_config", "z_min must be below z_max");
  if (!(clamping_min < occupancy_threshold && occupancy_threshold < clamping_max)) {
    return Status::Error("invalid_config",
                         "need clamping_min < occupancy_threshold < clamping_max");
  }
  if (prob_hit <= occupancy_threshold || prob_miss >= occupancy_threshold) {
    return Status::Error("invalid_config", "need prob_miss < occupancy_threshold < prob_hit");
  }
  if (window_half_size < 2 * resolution) {
    return Status::Error("invalid_config", "window_half_size must be at least two voxels");
  }
  const double cells = static_cast<double>(WindowCells(*this)) * WindowCells(*this) *
                       static_cast<double>(BandCells(*this));
  if (cells > kMaxScratchVoxels) {
    return Status::Error("invalid_config",
                         "window_half_size and z band hold more than 32 million voxels at this "
                         "resolution (" +
                             std::to_string(static_cast<long long>(cells)) + ")");
  }
  return Status::Ok();
}

struct ObstacleMemory::Impl {
  explicit Impl(const ObstacleMemoryOptions& o)
      : options(o), tree(o.resolution), grid_xy(WindowCells(o)), grid_z(BandCells(o)) {
    tree.setProbHit(o.prob_hit);
    tree.setProbMiss(o.prob_miss);
    tree.setClampingThresMin(o.clamping_min);
    tree.setClampingThresMax(o.clamping_max);
    tree.setOccupancyThres(o.occupancy_threshold);
    z_lo_key = LowestKeyAtOrAbove(o.z_min);
    z_hi_key = HighestKeyAtOrBelow(o.z_max);
    seen.assign((static_cast<std::size_t>(grid_xy) * grid_xy * grid_z + 63) / 64, 0);
  }

  // OctoMap keys are 16 bits around the origin: about +-1638 m at 5 cm.
  bool InKeyRange(double c) const {
    const double limit = 32767.0 * options.resolution;
    return std::isfinite(c) && std::abs(c) < limit;
  }
  // Keys of the voxels whose centres are the first at or above / last at or below c.
  unsigned LowestKeyAtOrAbove(double c) const {
    unsigned k = tree.coordToKey(c);
    if (tree.keyToCoord(static_cast<octomap::key_type>(k)) < c) ++k;
    return k;
  }
  unsigned HighestKeyAtOrBelow(double c) const {
    unsigned k = tree.coordToKey(c);
    if (tree.keyToCoord(static_cast<octomap::key_type>(k)) > c) --k;
    return k;
  }

  bool InWindowAndBand(const OcTreeKey& k) const {
    return k[0] >= lo_x && k[0] <= hi_x && k[1] >= lo_y && k[1] <= hi_y && k[2] >= z_lo_key &&
           k[2] <= z_hi_key;
  }
  std::size_t GridIndex(const OcTreeKey& k) const {
    return static_cast<std::size_t>(k[0] - lo_x) +
           static_cast<std::size_t>(grid_xy) *
               (static_cast<std::size_t>(k[1] - lo_y) +
                static_cast<std::size_t>(grid_xy) * static_cast<std::size_t>(k[2] - z_lo_key));
  }

  // Moves the window to the chair; returns the nodes deleted because they left it.
  std::size_t MoveWindow(const Eigen::Vector2f& chair) {
    const double h = options.window_half_size;
    const unsigned nlx = LowestKeyAtOrAbove(chair.x() - h);
    const unsigned nhx = HighestKeyAtOrBelow(chair.x() + h);
    const unsigned nly = LowestKeyAtOrAbove(chair.y() - h);
    const unsigned nhy = HighestKeyAtOrBelow(chair.y() + h);
    assert(static_cast<int>(nhx - nlx) < grid_xy && static_cast<int>(nhy - nly) < grid_xy);
    centre = chair;
    if (has_window && nlx == lo_x && nhx == hi_x && nly == lo_y && nhy == hi_y) return 0;
    has_window = true;
    lo_x = nlx;
    hi_x = nhx;
    lo_y = nly;
    hi_y = nhy;
    return tree.KeepOnlyXY(lo_x, hi_x, lo_y, hi_y);
  }

  // Marks a voxel as updated in this frame; false if it already was.
  bool Mark(const OcTreeKey& k) {
    const std::size_t i = GridIndex(k);
    const std::uint64_t bit = std::uint64_t{1} << (i & 63);
    std::uint64_t& word = seen[i >> 6];
    if (word & bit) return false;
    word |= bit;
    return true;
  }

  // Walks the voxels from the origin towards the centre of `end` (3D DDA, Amanatides & Woo),
  // marking every voxel before `end` free unless this frame marked it already.
  void Trace(const Eigen::Vector3d& origin, const OcTreeKey& start, const OcTreeKey& end) {
    const double res = options.resolution;
    const double half = 0.5 * res;
    int step[3];
    double t_max[3];
    double t_delta[3];
    int remaining = 0;
    for (int i = 0; i < 3; ++i) {
      const double start_centre = tree.keyToCoord(start[i]);
      const double d = tree.keyToCoord(end[i]) - origin[i];
      remaining += std::abs(static_cast<int>(end[i]) - static_cast<int>(start[i]));
      if (start[i] == end[i]) {
        step[i] = 0;
        t_max[i] = t_delta[i] = std::numeric_limits<double>::infinity();
      } else if (d > 0) {
        step[i] = 1;
        t_max[i] = (start_centre + half - origin[i]) / d;
        t_delta[i] = res / d;
      } else {
        step[i] = -1;
        t_max[i] = (start_centre - half - origin[i]) / d;
        t_delta[i] = -res / d;
      }
    }
    // The walk keeps scratch-grid coordinates (relative to the window and band, possibly
    // outside them) and the grid index up to date incrementally: this loop is the hot spot.
    const int size[3] = {static_cast<int>(hi_x - lo_x) + 1, static_cast<int>(hi_y - lo_y) + 1,
                         static_cast<int>(z_hi_key - z_lo_key) + 1};
    const std::int64_t stride[3] = {1, grid_xy, std::int64_t{grid_xy} * grid_xy};
    int c[3] = {static_cast<int>(start[0]) - static_cast<int>(lo_x),
                static_cast<int>(start[1]) - static_cast<int>(lo_y),
                static_cast<int>(start[2]) - static_cast<int>(z_lo_key)};
    std::int64_t index = c[0] * stride[0] + c[1] * stride[1] + c[2] * stride[2];
    OcTreeKey key = start;
    // Exactly `remaining` voxel steps lead from start to end; stop there even if rounding made
    // the walk drift by a voxel.
    for (; remaining > 0; --remaining) {
      if (static_cast<unsigned>(c[0]) < static_cast<unsigned>(size[0]) &&
          static_cast<unsigned>(c[1]) < static_cast<unsigned>(size[1]) &&
          static_cast<unsigned>(c[2]) < static_cast<unsigned>(size[2])) {
        const auto i = static_cast<std::size_t>(index);
        std::uint64_t& word = seen[i >> 6];
        const std::uint64_t bit = std::uint64_t{1} << (i & 63);
        if (!(word & bit)) {
          word |= bit;
          free_keys.push_back(key);
        }
      }
      const int dim =
          t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
      key[dim] = static_cast<octomap::key_type>(key[dim] + step[dim]);
      c[dim] += step[dim];
      index += step[dim] * stride[dim];
      t_max[dim] += t_delta[dim];
      if (key == end) return;
    }
  }

  // Sorts a point into hit or pass-through endpoint keys, cutting it at max_range.
  void Classify(const Eigen::Vector3d& origin, const Eigen::Vector3f& p, bool hit) {
    Eigen::Vector3d end = p.cast<double>();
    const Eigen::Vector3d d = end - origin;
    const double len = d.norm();
    if (!std::isfinite(len)) return;
    if (len > options.max_range) {
      end = origin + d * (options.max_range / len);
      hit = false;
    }
    if (!InKeyRange(end.x()) || !InKeyRange(end.y()) || !InKeyRange(end.z())) return;
    const OcTreeKey k = tree.coordToKey(end.x(), end.y(), end.z());
    if (hit && InWindowAndBand(k)) {
      hit_keys.push_back(Pack(k));
    } else {
      end_keys.push_back(Pack(k));
    }
  }

  ObstacleMemoryOptions options;
  internal::MemoryTree tree;
  unsigned z_lo_key = 0, z_hi_key = 0;

  bool has_window = false;
  unsigned lo_x = 0, hi_x = 0, lo_y = 0, hi_y = 0;
  Eigen::Vector2f centre = Eigen::Vector2f::Zero();

  // Per-frame scratch, kept to avoid reallocating: one bit per voxel of the window and band marks
  // the voxels already updated in this frame (a bitset: 100 kB at the defaults, it stays in
  // cache, where a hash set of keys would not).
  int grid_xy;
  int grid_z;
  std::vector<std::uint64_t> seen;
  std::vector<std::uint64_t> hit_keys;
  std::vector<std::uint64_t> end_keys;
  std::vector<OcTreeKey> free_keys;
  mutable std::vector<std::uint64_t> single_voxels;  // OccupiedCells2D's scratch
};

ObstacleMemory::ObstacleMemory(const ObstacleMemoryOptions& options)
    : impl_(std::make_unique<Impl>(options)) {
  assert(options.Validate().ok());
}
ObstacleMemory::~ObstacleMemory() = default;
ObstacleMemory::ObstacleMemory(ObstacleMemory&&) noexcept = default;
ObstacleMemory& ObstacleMemory::operator=(ObstacleMemory&&) noexcept = default;

InsertStats ObstacleMemory::Insert(const std::vector<Eigen::Vector3f>& hits,
                                   const std::vector<Eigen::Vector3f>& pass_through,
                                   const Eigen::Vector3f& sensor_origin,
                                   const Eigen::Vector2f& chair_xy) {
  Impl& m = *impl_;
  InsertStats stats;
  const Eigen::Vector3d origin = sensor_origin.cast<double>();
  const double h = m.options.window_half_size;
  if (!m.InKeyRange(std::abs(chair_xy.x()) + h) || !m.InKeyRange(std::abs(chair_xy.y()) + h) ||
      !m.InKeyRange(origin.x()) || !m.InKeyRange(origin.y()) || !m.InKeyRange(origin.z())) {
    return stats;  // beyond OctoMap's key range (about 1.6 km at 5 cm): nothing to insert
  }
  stats.nodes_deleted = m.MoveWindow(chair_xy);

  m.hit_keys.clear();
  m.end_keys.clear();
  m.free_keys.clear();
  for (const Eigen::Vector3f& p : hits) m.Classify(origin, p, true);
  for (const Eigen::Vector3f& p : pass_through) m.Classify(origin, p, false);
  SortUnique(m.hit_keys);
  SortUnique(m.end_keys);

  // Hits first, so that rays of this frame never free a voxel this frame saw occupied.
  std::fill(m.seen.begin(), m.seen.end(), 0);
  for (std::uint64_t p : m.hit_keys) m.Mark(Unpack(p));

  const OcTreeKey start = m.tree.coordToKey(origin.x(), origin.y(), origin.z());
  for (std::uint64_t p : m.hit_keys) m.Trace(origin, start, Unpack(p));
  stats.rays = m.hit_keys.size();
  auto next_hit = m.hit_keys.begin();
  for (std::uint64_t p : m.end_keys) {
    // An end in a hit voxel repeats that hit's ray.
    while (next_hit != m.hit_keys.end() && *next_hit < p) ++next_hit;
    if (next_hit != m.hit_keys.end() && *next_hit == p) continue;
    m.Trace(origin, start, Unpack(p));
    ++stats.rays;
  }

  for (const OcTreeKey& k : m.free_keys) m.tree.updateNode(k, false);
  for (std::uint64_t p : m.hit_keys) m.tree.updateNode(Unpack(p), true);
  stats.free_voxels = m.free_keys.size();
  stats.hit_voxels = m.hit_keys.size();
  return stats;
}

InsertStats ObstacleMemory::Insert(const LabeledCloud& cloud_base,
                                   const Eigen::Isometry3f& odom_T_base,
                                   const Eigen::Vector3f& sensor_origin_base) {
  assert(cloud_base.points.size() == cloud_base.labels.size());
  std::vector<Eigen::Vector3f> hits;
  std::vector<Eigen::Vector3f> pass;
  hits.reserve(cloud_base.points.size());
  pass.reserve(cloud_base.points.size());
  for (std::size_t i = 0; i < cloud_base.points.size(); ++i) {
    const Eigen::Vector3f p = odom_T_base * cloud_base.points[i];
    (cloud_base.labels[i] == PointLabel::kObstacle ? hits : pass).push_back(p);
  }
  const Eigen::Vector3f chair = odom_T_base.translation();
  return Insert(hits, pass, odom_T_base * sensor_origin_base, chair.head<2>());
}

Cells2D ObstacleMemory::OccupiedCells2D(float z_lo, float z_hi) const {
  const Impl& m = *impl_;
  Cells2D out;
  out.cell_size = static_cast<float>(m.options.resolution);
  if (!m.has_window || m.tree.size() == 0 || !(z_lo <= z_hi)) return out;
  const unsigned zl = std::max(m.z_lo_key, m.LowestKeyAtOrAbove(std::max(z_lo, -1e3f)));
  const unsigned zh = std::min(m.z_hi_key, m.HighestKeyAtOrBelow(std::min(z_hi, 1e3f)));
  if (zl > zh) return out;

  const unsigned nx = m.hi_x - m.lo_x + 1;
  const unsigned ny = m.hi_y - m.lo_y + 1;
  std::vector<std::uint8_t> column(static_cast<std::size_t>(nx) * ny, 0);
  const auto mark = [&](unsigned x0, unsigned x1, unsigned y0, unsigned y1) {
    for (unsigned x = std::max(x0, m.lo_x); x <= std::min(x1, m.hi_x); ++x) {
      for (unsigned y = std::max(y0, m.lo_y); y <= std::min(y1, m.hi_y); ++y) {
        column[static_cast<std::size_t>(x - m.lo_x) * ny + (y - m.lo_y)] = 1;
      }
    }
  };
  // Neighbours are looked for in the whole band, not only in [z_lo, z_hi].
  const OcTreeKey min_key(static_cast<octomap::key_type>(m.lo_x),
                          static_cast<octomap::key_type>(m.lo_y),
                          static_cast<octomap::key_type>(m.z_lo_key));
  const OcTreeKey max_key(static_cast<octomap::key_type>(m.hi_x),
                          static_cast<octomap::key_type>(m.hi_y),
                          static_cast<octomap::key_type>(m.z_hi_key));
  const unsigned depth = m.tree.getTreeDepth();
  std::vector<std::uint64_t>& single = m.single_voxels;  // occupied voxels not pruned into more
  single.clear();
  for (auto it = m.tree.begin_leafs_bbx(min_key, max_key), end = m.tree.end_leafs_bbx(); it != end;
       ++it) {
    if (!m.tree.isNodeOccupied(*it)) continue;
    // A pruned leaf covers size x size x size voxels from its index key: never isolated.
    const unsigned size = 1u << (depth - it.getDepth());
    const OcTreeKey k0 = it.getIndexKey();
    if (size == 1 && m.options.drop_isolated_voxels) {
      single.push_back(Pack(k0));
      continue;
    }
    if (k0[2] + size - 1 < zl || k0[2] > zh) continue;
    mark(k0[0], k0[0] + size - 1, k0[1], k0[1] + size - 1);
  }
  std::sort(single.begin(), single.end());
  const auto occupied = [&](const OcTreeKey& k) {
    if (std::binary_search(single.begin(), single.end(), Pack(k))) return true;
    const internal::MemoryNode* node = m.tree.search(k);
    return node != nullptr && m.tree.isNodeOccupied(node);
  };
  for (std::uint64_t packed : single) {
    const OcTreeKey k = Unpack(packed);
    if (k[2] < zl || k[2] > zh) continue;
    bool supported = false;
    for (int dz = -1; dz <= 1 && !supported; ++dz) {
      for (int dy = -1; dy <= 1 && !supported; ++dy) {
        for (int dx = -1; dx <= 1 && !supported; ++dx) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          supported = occupied(OcTreeKey(static_cast<octomap::key_type>(k[0] + dx),
                                         static_cast<octomap::key_type>(k[1] + dy),
                                         static_cast<octomap::key_type>(k[2] + dz)));
        }
      }
    }
    if (supported) mark(k[0], k[0], k[1], k[1]);
  }
  for (unsigned ix = 0; ix < nx; ++ix) {
    for (unsigned iy = 0; iy < ny; ++iy) {
      if (!column[static_cast<std::size_t>(ix) * ny + iy]) continue;
      out.centres.emplace_back(
          static_cast<float>(m.tree.keyToCoord(static_cast<octomap::key_type>(m.lo_x + ix))),
          static_cast<float>(m.tree.keyToCoord(static_cast<octomap::key_type>(m.lo_y + iy))));
    }
  }
  return out;
}

std::size_t ObstacleMemory::ForgetColumns(const Eigen::Vector2f& centre, float radius) {
  Impl& m = *impl_;
  if (!m.has_window || m.tree.size() == 0 || !(radius >= 0.0f) || !centre.allFinite()) return 0;
  const double r = radius;
  if (!m.InKeyRange(std::abs(centre.x()) + r) || !m.InKeyRange(std::abs(centre.y()) + r)) return 0;
  const unsigned x0 = std::max(m.lo_x, m.LowestKeyAtOrAbove(centre.x() - r));
  const unsigned x1 = std::min(m.hi_x, m.HighestKeyAtOrBelow(centre.x() + r));
  const unsigned y0 = std::max(m.lo_y, m.LowestKeyAtOrAbove(centre.y() - r));
  const unsigned y1 = std::min(m.hi_y, m.HighestKeyAtOrBelow(centre.y() + r));
  // Just below the threshold, as if never seen: free now, and the next hit there (something
  // real that was hidden behind the person) occupies it again at once.
  const float forgotten = m.tree.getOccupancyThresLog() - 0.01f;
  std::size_t freed = 0;
  for (unsigned x = x0; x <= x1 && x0 <= x1; ++x) {
    for (unsigned y = y0; y <= y1 && y0 <= y1; ++y) {
      const double dx = m.tree.keyToCoord(static_cast<octomap::key_type>(x)) - centre.x();
      const double dy = m.tree.keyToCoord(static_cast<octomap::key_type>(y)) - centre.y();
      if (dx * dx + dy * dy > r * r) continue;
      for (unsigned z = m.z_lo_key; z <= m.z_hi_key; ++z) {
        const OcTreeKey k(static_cast<octomap::key_type>(x), static_cast<octomap::key_type>(y),
                          static_cast<octomap::key_type>(z));
        const internal::MemoryNode* node = m.tree.search(k);
        if (node == nullptr || !m.tree.isNodeOccupied(node)) continue;
        m.tree.setNodeValue(k, forgotten);
        ++freed;
      }
    }
  }
  return freed;
}

Occupancy ObstacleMemory::At(const Eigen::Vector3f& point) const {
  const Impl& m = *impl_;
  if (!m.InKeyRange(point.x()) || !m.InKeyRange(point.y()) || !m.InKeyRange(point.z())) {
    return Occupancy::kUnknown;
  }
  const internal::MemoryNode* node = m.tree.search(point.x(), point.y(), point.z());
  if (node == nullptr) return Occupancy::kUnknown;
  return m.tree.isNodeOccupied(node) ? Occupancy::kOccupied : Occupancy::kFree;
}

std::size_t ObstacleMemory::NodeCount() const { return impl_->tree.size(); }
std::size_t ObstacleMemory::MemoryBytes() const { return impl_->tree.memoryUsage(); }
Eigen::Vector2f ObstacleMemory::window_centre() const { return impl_->centre; }
const ObstacleMemoryOptions& ObstacleMemory::options() const { return impl_->options; }

void ObstacleMemory::Clear() {
  impl_->tree.clear();
  impl_->has_window = false;
}

}  // namespace autochair::nav::perception
