#include "nav/doors/cloud_prep.h"

#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>

namespace autochair::nav::doors {

PreparedCloud PrepareCloud(std::span<const Eigen::Vector3f> points, const DetectRequest& request,
                           const DoorOptions& options) {
  PreparedCloud out;
  out.full.reserve(points.size());
  Eigen::Vector2f axis = Eigen::Vector2f::UnitX();
  if (request.cut && request.cut->axis.norm() > 1e-6f) axis = request.cut->axis.normalized();
  const auto floor = static_cast<float>(options.floor_clearance);
  for (const Eigen::Vector3f& p : points) {
    if (!p.allFinite() || p.z() < floor) continue;
    if (request.cut && axis.dot(p.head<2>() - request.cut->origin) > request.cut->max_distance) {
      continue;
    }
    out.full.push_back(p);
  }
  if (options.voxel_leaf <= 0 || out.full.empty()) {
    out.coarse = out.full;
    return out;
  }
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->reserve(out.full.size());
  for (const Eigen::Vector3f& p : out.full) cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  const auto leaf = static_cast<float>(options.voxel_leaf);
  grid.setLeafSize(leaf, leaf, leaf);
  grid.setInputCloud(cloud);
  pcl::PointCloud<pcl::PointXYZ> filtered;
  grid.filter(filtered);
  out.coarse.reserve(filtered.size());
  for (const pcl::PointXYZ& p : filtered) out.coarse.emplace_back(p.x, p.y, p.z);
  return out;
}

}  // namespace autochair::nav::doors
