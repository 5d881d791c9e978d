#include "nav/doors/wall_extraction.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_parallel_plane.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <memory>
#include <numbers>
#include <optional>

namespace autochair::nav::doors {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

// PCL seeds its sample generator with a constant or the clock; this exposes the seed so that
// every call, and every wall within a call, samples reproducibly from DoorOptions::seed.
class SeededVerticalPlane : public pcl::SampleConsensusModelParallelPlane<pcl::PointXYZ> {
 public:
  explicit SeededVerticalPlane(const Cloud::ConstPtr& cloud)
      : pcl::SampleConsensusModelParallelPlane<pcl::PointXYZ>(cloud) {}
  void Seed(unsigned seed) { rng_alg_.seed(seed); }
};

// The least-squares vertical plane through the listed points: the principal direction of their
// floor projections.
std::optional<WallLine> FitVerticalPlane(const std::vector<Eigen::Vector3f>& points,
                                         const pcl::Indices& indices,
                                         const Eigen::Vector2f& viewpoint) {
  if (indices.size() < 2) return std::nullopt;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const int i : indices) mean += points[static_cast<std::size_t>(i)].head<2>().cast<double>();
  mean /= static_cast<double>(indices.size());
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const int i : indices) {
    const Eigen::Vector2d d = points[static_cast<std::size_t>(i)].head<2>().cast<double>() - mean;
    scatter += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(scatter);
  const Eigen::Vector2d normal = solver.eigenvectors().col(0);  // smallest eigenvalue
  return WallLineFromPlane(
      Eigen::Vector4f(static_cast<float>(normal.x()), static_cast<float>(normal.y()), 0.0f,
                      static_cast<float>(-normal.dot(mean))),
      viewpoint);
}

}  // namespace

std::optional<WallFit> FindWall(const std::vector<Eigen::Vector3f>& points,
                                const Eigen::Vector2f& viewpoint, const DoorOptions& options,
                                unsigned seed) {
  if (points.size() < 3 || static_cast<int>(points.size()) < options.min_wall_points) {
    return std::nullopt;
  }
  auto cloud = std::make_shared<Cloud>();
  cloud->reserve(points.size());
  for (const Eigen::Vector3f& p : points) cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));

  const double tolerance = options.vertical_tolerance_deg * std::numbers::pi / 180.0;
  auto model = std::make_shared<SeededVerticalPlane>(cloud);
  model->Seed(seed);
  model->setAxis(Eigen::Vector3f::UnitZ());
  model->setEpsAngle(tolerance);
  pcl::RandomSampleConsensus<pcl::PointXYZ> ransac(model, options.ransac_distance);
  ransac.setMaxIterations(options.ransac_iterations);
  if (!ransac.computeModel()) return std::nullopt;

  pcl::Indices inliers;
  ransac.getInliers(inliers);
  Eigen::VectorXf coefficients;
  ransac.getModelCoefficients(coefficients);
  if (static_cast<int>(inliers.size()) < options.min_wall_points) return std::nullopt;

  // A wall is vertical: refit it as a vertical plane, a least-squares line through the inliers'
  // floor projections, and reselect (twice, as the inliers move with the plane). RANSAC's best
  // sample may lean by up to the tolerance, which at z = 0 moves a wall by centimetres.
  std::optional<WallLine> line =
      WallLineFromPlane(Eigen::Vector4f(coefficients.head<4>()), viewpoint);
  for (int pass = 0; pass < 2 && line; ++pass) {
    line = FitVerticalPlane(points, inliers, viewpoint);
    if (!line) break;
    inliers.clear();
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (std::abs(line->Across(points[i].head<2>())) <= options.ransac_distance) {
        inliers.push_back(static_cast<int>(i));
      }
    }
  }
  if (!line || static_cast<int>(inliers.size()) < options.min_wall_points) return std::nullopt;
  return WallFit{*line, std::vector<int>(inliers.begin(), inliers.end())};
}

std::vector<Eigen::Vector3f> WallBand(const std::vector<Eigen::Vector3f>& points,
                                      const WallLine& line, float behind,
                                      const DoorOptions& options) {
  std::vector<Eigen::Vector3f> band;
  const auto d = static_cast<float>(options.ransac_distance);
  const auto lo = static_cast<float>(options.band_min_z);
  const auto hi = static_cast<float>(options.band_max_z);
  for (const Eigen::Vector3f& p : points) {
    if (p.z() < lo || p.z() >= hi) continue;
    const float across = line.Across(p.head<2>());
    if (across <= d && across >= -behind) band.push_back(p);
  }
  return band;
}

std::vector<Eigen::Vector3f> RemoveIndices(const std::vector<Eigen::Vector3f>& points,
                                           const std::vector<int>& indices) {
  std::vector<char> drop(points.size(), 0);
  for (int i : indices) drop[static_cast<std::size_t>(i)] = 1;
  std::vector<Eigen::Vector3f> kept;
  kept.reserve(points.size() - indices.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!drop[i]) kept.push_back(points[i]);
  }
  return kept;
}

}  // namespace autochair::nav::doors
