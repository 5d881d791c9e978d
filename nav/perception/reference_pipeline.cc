#include "nav/perception/reference_pipeline.h"

#include <pcl/common/transforms.h>
#include <pcl/features/normal_3d.h>
#include <pcl/filters/passthrough.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace autochair::nav::perception {

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

constexpr double kPi = 3.14159265358979323846;

// 2D cells of cell_size anchored at the base origin, as sorted unique keys (x major).
std::vector<std::uint64_t> CellKeys(const std::vector<Eigen::Vector3f>& points, double cell) {
  constexpr std::int64_t kOffset = std::int64_t{1} << 31;
  std::vector<std::uint64_t> keys;
  keys.reserve(points.size());
  for (const Eigen::Vector3f& p : points) {
    const auto ix = static_cast<std::int64_t>(std::floor(p.x() / cell)) + kOffset;
    const auto iy = static_cast<std::int64_t>(std::floor(p.y() / cell)) + kOffset;
    keys.push_back((static_cast<std::uint64_t>(ix) << 32) | static_cast<std::uint64_t>(iy));
  }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  return keys;
}

Eigen::Vector2f CellCentre(std::uint64_t key, double cell) {
  constexpr std::int64_t kOffset = std::int64_t{1} << 31;
  const auto ix = static_cast<std::int64_t>(key >> 32) - kOffset;
  const auto iy = static_cast<std::int64_t>(key & 0xffffffffULL) - kOffset;
  return {static_cast<float>((static_cast<double>(ix) + 0.5) * cell),
          static_cast<float>((static_cast<double>(iy) + 0.5) * cell)};
}

}  // namespace

struct ReferencePipeline::Impl {
  Impl(const CameraIntrinsics& i, const CameraMount& m, const PerceptionOptions& o,
       const ReferencePipelineOptions& r)
      : intrinsics(i), options(o), reference(r) {
    const Eigen::Isometry3d base_T_camera = m.base_T_camera();
    base_T_camera_f = base_T_camera.cast<float>().matrix();
    camera_in_base = base_T_camera.translation().cast<float>();
    ComputeScanSpan(base_T_camera.linear());
    cos_threshold = static_cast<float>(std::cos(o.normal_threshold_deg * kPi / 180.0));
  }

  // The scan covers the azimuths of the image's edge rays in base (a pitched camera sees a wider
  // azimuth span at its bottom corners than atan(cx / fx)).
  void ComputeScanSpan(const Eigen::Matrix3d& r) {
    double lo = kPi;
    double hi = -kPi;
    const double us[] = {0.0, intrinsics.cx, intrinsics.width - 1.0};
    const double vs[] = {0.0, intrinsics.cy, intrinsics.height - 1.0};
    for (double u : us) {
      for (double v : vs) {
        const Eigen::Vector3d d = r * Eigen::Vector3d((u - intrinsics.cx) / intrinsics.fx,
                                                      (v - intrinsics.cy) / intrinsics.fy, 1.0);
        const double a = std::atan2(d.y(), d.x());
        lo = std::min(lo, a);
        hi = std::max(hi, a);
      }
    }
    const double inc = options.scan_angle_increment_deg * kPi / 180.0;
    scan_increment = static_cast<float>(inc);
    scan_angle_min = static_cast<float>(std::floor(lo / inc) * inc);
    scan_bins = std::max(1, static_cast<int>(std::ceil((hi - scan_angle_min) / inc)));
  }

  Result<PerceptionFrame> Process(const RgbdFrame& frame);
  void BackProject(const RgbdFrame& frame);
  void Label(PerceptionFrame& out);
  void MakeScan(PerceptionFrame& out) const;

  CameraIntrinsics intrinsics;
  PerceptionOptions options;
  ReferencePipelineOptions reference;
  Eigen::Matrix4f base_T_camera_f;
  Eigen::Vector3f camera_in_base;
  float cos_threshold = 0.0f;
  float scan_angle_min = 0.0f;
  float scan_increment = 0.0f;
  int scan_bins = 0;

  // PCL objects and clouds are kept between frames to reuse their buffers.
  Cloud::Ptr optical{new Cloud};
  Cloud::Ptr in_range{new Cloud};
  Cloud::Ptr base{new Cloud};
  Cloud::Ptr voxels{new Cloud};
  Cloud::Ptr kept{new Cloud};
  pcl::PointCloud<pcl::Normal>::Ptr normals{new pcl::PointCloud<pcl::Normal>};
  pcl::PassThrough<pcl::PointXYZ> range_cut;
  pcl::PassThrough<pcl::PointXYZ> height_cut{true};  // true: keeps the removed indices
  pcl::VoxelGrid<pcl::PointXYZ> voxel_grid;
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> normal_estimation;
  pcl::search::KdTree<pcl::PointXYZ>::Ptr normal_tree{new pcl::search::KdTree<pcl::PointXYZ>};
  pcl::search::KdTree<pcl::PointXYZ>::Ptr cluster_tree{new pcl::search::KdTree<pcl::PointXYZ>};
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> clustering;
  std::vector<Eigen::Vector3f> obstacle_points;
  std::vector<Eigen::Vector3f> ground_points;
};

void ReferencePipeline::Impl::BackProject(const RgbdFrame& frame) {
  // The same pixels as our pipeline: StridesFor(decimation) (4 keeps every other row and column).
  const PixelStrides n = StridesFor(options.decimation);
  optical->clear();
  optical->reserve(static_cast<std::size_t>(intrinsics.width / n.x + 1) *
                   static_cast<std::size_t>(intrinsics.height / n.y + 1));
  for (int v = 0; v < intrinsics.height; v += n.y) {
    const float y_over_z = static_cast<float>((v - intrinsics.cy) / intrinsics.fy);
    const std::uint16_t* row =
        frame.depth_mm.data() + static_cast<std::size_t>(v) * intrinsics.width;
    for (int u = 0; u < intrinsics.width; u += n.x) {
      if (row[u] == 0) continue;  // no return
      const float z = 0.001f * static_cast<float>(row[u]);
      const float x_over_z = static_cast<float>((u - intrinsics.cx) / intrinsics.fx);
      optical->push_back(pcl::PointXYZ(x_over_z * z, y_over_z * z, z));
    }
  }
}

Result<PerceptionFrame> ReferencePipeline::Impl::Process(const RgbdFrame& frame) {
  if (!frame.HasConsistentSize()) {
    return Status::Error("invalid_frame", "depth image size does not match its intrinsics");
  }
  if (frame.intrinsics.width != intrinsics.width || frame.intrinsics.height != intrinsics.height) {
    return Status::Error("invalid_frame", "frame is " + std::to_string(frame.intrinsics.width) +
                                              "x" + std::to_string(frame.intrinsics.height) +
                                              ", camera is " + std::to_string(intrinsics.width) +
                                              "x" + std::to_string(intrinsics.height));
  }
  PerceptionFrame out;
  out.stamp = frame.stamp;
  out.cell_size = static_cast<float>(options.cell_size);

  BackProject(frame);
  range_cut.setInputCloud(optical);
  range_cut.setFilterFieldName("z");
  range_cut.setFilterLimits(static_cast<float>(options.min_range),
                            static_cast<float>(options.max_range));
  range_cut.filter(*in_range);
  pcl::transformPointCloud(*in_range, *base, base_T_camera_f);

  voxel_grid.setInputCloud(base);
  const auto leaf = static_cast<float>(options.voxel_size);
  voxel_grid.setLeafSize(leaf, leaf, leaf);
  voxel_grid.filter(*voxels);

  height_cut.setInputCloud(voxels);
  height_cut.setFilterFieldName("z");
  height_cut.setFilterLimits(-std::numeric_limits<float>::max(),
                             static_cast<float>(options.max_obstacle_height));
  height_cut.filter(*kept);
  const pcl::IndicesConstPtr above = height_cut.getRemovedIndices();

  Label(out);
  for (int i : *above) {
    out.cloud.points.push_back((*voxels)[i].getVector3fMap());
    out.cloud.labels.push_back(PointLabel::kIgnored);
  }

  const std::vector<std::uint64_t> obstacle_keys = CellKeys(obstacle_points, options.cell_size);
  const std::vector<std::uint64_t> ground_keys = CellKeys(ground_points, options.cell_size);
  for (std::uint64_t k : obstacle_keys) {
    out.obstacle_cells.push_back(CellCentre(k, options.cell_size));
  }
  // A cell that holds an obstacle is not drivable floor, even if floor shows around it.
  for (std::uint64_t k : ground_keys) {
    if (!std::binary_search(obstacle_keys.begin(), obstacle_keys.end(), k)) {
      out.ground_cells.push_back(CellCentre(k, options.cell_size));
    }
  }
  MakeScan(out);
  return out;
}

void ReferencePipeline::Impl::Label(PerceptionFrame& out) {
  obstacle_points.clear();
  ground_points.clear();
  const std::size_t n = kept->size();
  std::vector<PointLabel> labels(n, PointLabel::kObstacle);
  if (n > 0) {
    normal_tree->setInputCloud(kept);
    normal_estimation.setInputCloud(kept);
    normal_estimation.setSearchMethod(normal_tree);
    normal_estimation.setRadiusSearch(reference.normal_radius);
    // Turn normals towards the camera, so a floor's normal points up and a table's underside
    // (seen from below) points down, away from up.
    normal_estimation.setViewPoint(camera_in_base.x(), camera_in_base.y(), camera_in_base.z());
    normal_estimation.compute(*normals);

    // Horizontal points, and points without a normal as one-point surfaces.
    pcl::IndicesPtr horizontal(new pcl::Indices);
    std::vector<int> lonely;
    for (std::size_t i = 0; i < n; ++i) {
      const pcl::Normal& nm = (*normals)[i];
      if (!std::isfinite(nm.normal_z)) {
        lonely.push_back(static_cast<int>(i));
      } else if (nm.normal_z >= cos_threshold) {
        horizontal->push_back(static_cast<int>(i));
      }
    }
    const auto ground_max = static_cast<float>(options.ground_centroid_max);
    for (int i : lonely) {
      if ((*kept)[i].z < ground_max) labels[i] = PointLabel::kGround;
    }
    if (!horizontal->empty()) {
      std::vector<pcl::PointIndices> surfaces;
      clustering.setInputCloud(kept);
      clustering.setIndices(horizontal);
      clustering.setSearchMethod(cluster_tree);
      clustering.setClusterTolerance(reference.cluster_tolerance);
      clustering.setMinClusterSize(1);
      clustering.setMaxClusterSize(std::numeric_limits<int>::max());
      clustering.extract(surfaces);
      for (const pcl::PointIndices& s : surfaces) {
        double z_sum = 0.0;
        for (int i : s.indices) z_sum += (*kept)[i].z;
        if (z_sum / static_cast<double>(s.indices.size()) >= ground_max) continue;
        for (int i : s.indices) labels[i] = PointLabel::kGround;
      }
    }
  }
  out.cloud.points.reserve(voxels->size());
  out.cloud.labels.reserve(voxels->size());
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f p = (*kept)[i].getVector3fMap();
    out.cloud.points.push_back(p);
    out.cloud.labels.push_back(labels[i]);
    (labels[i] == PointLabel::kObstacle ? obstacle_points : ground_points).push_back(p);
  }
}

// pointcloud_to_laserscan style: the nearest obstacle per bearing bin, ranges from the base
// origin in the plane, up to scan_range_max. The bins are filled from the 2D cells, each over the
// bearings its square covers, not from single points: voxel centroids 5 cm apart would leave most
// 0.5 degree bins empty beyond a metre (a bin is 2.6 cm wide at 3 m). A bin without an obstacle
// is clear (+inf) where ground cells cover it, else unknown (NaN): the camera only vouches for
// bearings along which it saw floor.
void ReferencePipeline::Impl::MakeScan(PerceptionFrame& out) const {
  LaserScan& scan = out.scan;
  scan.stamp = out.stamp;
  scan.angle_min = scan_angle_min;
  scan.angle_increment = scan_increment;
  scan.range_min = 0.0f;
  scan.range_max = static_cast<float>(options.scan_range_max);
  scan.ranges.assign(static_cast<std::size_t>(scan_bins), LaserScan::kUnknown);
  const float half_diagonal = static_cast<float>(options.cell_size * std::sqrt(0.5));
  // Calls f(bin, range) for every bin the cell centred at c covers.
  auto for_bins = [&](const Eigen::Vector2f& c, auto&& f) {
    const float range = c.norm();
    if (range > scan.range_max || range <= half_diagonal) return;
    const float bearing = std::atan2(c.y(), c.x());
    const float half_span = std::asin(half_diagonal / range);
    const int b0 = std::max(
        0, static_cast<int>(std::floor((bearing - half_span - scan_angle_min) / scan_increment)));
    const int b1 = std::min(
        scan_bins - 1,
        static_cast<int>(std::floor((bearing + half_span - scan_angle_min) / scan_increment)));
    for (int b = b0; b <= b1; ++b) f(static_cast<std::size_t>(b), range);
  };
  for (const Eigen::Vector2f& c : out.ground_cells) {
    for_bins(c, [&](std::size_t b, float) { scan.ranges[b] = LaserScan::kClear; });
  }
  for (const Eigen::Vector2f& c : out.obstacle_cells) {
    for_bins(c, [&](std::size_t b, float r) {
      float& slot = scan.ranges[b];
      if (!std::isfinite(slot) || r < slot) slot = r;
    });
  }
}

ReferencePipeline::ReferencePipeline(const CameraIntrinsics& intrinsics, const CameraMount& mount,
                                     const PerceptionOptions& options,
                                     const ReferencePipelineOptions& reference)
    : impl_(std::make_unique<Impl>(intrinsics, mount, options, reference)) {
  assert(options.Validate().ok());
}
ReferencePipeline::~ReferencePipeline() = default;
ReferencePipeline::ReferencePipeline(ReferencePipeline&&) noexcept = default;
ReferencePipeline& ReferencePipeline::operator=(ReferencePipeline&&) noexcept = default;

Result<PerceptionFrame> ReferencePipeline::Process(const RgbdFrame& frame) {
  return impl_->Process(frame);
}

}  // namespace autochair::nav::perception
