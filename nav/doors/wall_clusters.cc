#include "nav/doors/wall_clusters.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <algorithm>
#include <limits>
#include <memory>

namespace autochair::nav::doors {

std::vector<WallSegment> ClusterWall(const std::vector<Eigen::Vector3f>& band, const WallLine& line,
                                     const DoorOptions& options) {
  std::vector<WallSegment> segments;
  if (band.empty()) return segments;
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->reserve(band.size());
  for (const Eigen::Vector3f& p : band) cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  auto tree = std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
  tree->setInputCloud(cloud);

  pcl::EuclideanClusterExtraction<pcl::PointXYZ> extraction;
  extraction.setClusterTolerance(options.cluster_tolerance);
  extraction.setMinClusterSize(options.cluster_min_size);
  extraction.setMaxClusterSize(options.cluster_max_size);
  extraction.setSearchMethod(tree);
  extraction.setInputCloud(cloud);
  std::vector<pcl::PointIndices> clusters;
  extraction.extract(clusters);

  for (const pcl::PointIndices& cluster : clusters) {
    WallSegment s{std::numeric_limits<float>::max(), std::numeric_limits<float>::lowest(),
                  static_cast<int>(cluster.indices.size())};
    for (int i : cluster.indices) {
      const float t = line.Along(band[static_cast<std::size_t>(i)].head<2>());
      s.t_min = std::min(s.t_min, t);
      s.t_max = std::max(s.t_max, t);
    }
    segments.push_back(s);
  }
  std::sort(segments.begin(), segments.end(),
            [](const WallSegment& a, const WallSegment& b) { return a.t_min < b.t_min; });
  return segments;
}

WallView MakeWallView(const WallLine& line, const std::vector<Eigen::Vector3f>& coarse_band,
                      const std::vector<Eigen::Vector3f>& full_band, const DoorOptions& options) {
  WallView view{line, ClusterWall(coarse_band, line, options), {}};
  view.band_t.reserve(full_band.size());
  for (const Eigen::Vector3f& p : full_band) view.band_t.push_back(line.Along(p.head<2>()));
  std::sort(view.band_t.begin(), view.band_t.end());
  return view;
}

int CountBandPoints(const WallView& view, const WallSegment& segment, float pad) {
  const auto lo = std::lower_bound(view.band_t.begin(), view.band_t.end(), segment.t_min - pad);
  const auto hi = std::upper_bound(lo, view.band_t.end(), segment.t_max + pad);
  return static_cast<int>(hi - lo);
}

}  // namespace autochair::nav::doors
