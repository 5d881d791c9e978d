#include "tests/nav/doors/door_cloud_generator.h"

#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <tuple>

namespace autochair::nav::doors::testing {
namespace {

Box MakeBox(double x0, double y0, double z0, double x1, double y1, double z1) {
  return Box{Eigen::Vector3d(x0, y0, z0), Eigen::Vector3d(x1, y1, z1)};
}

std::vector<Box> SceneBoxes(const DoorScene& s) {
  std::vector<Box> boxes;
  const double half = s.width / 2, l = s.wall_half_length, t = s.wall_thickness;
  const double h = s.wall_height;
  if (!s.opening) {
    boxes.push_back(MakeBox(-l, 0, 0, l, t, h));
  } else {
    boxes.push_back(MakeBox(-l, 0, 0, -half, t, h));
    boxes.push_back(MakeBox(half, 0, 0, l, t, h));
    if (s.header_z < h) boxes.push_back(MakeBox(-half, 0, s.header_z, half, t, h));
    const bool both = s.leaf == DoorScene::Leaf::kBoth;
    const double leaf_width = both ? half : s.width;
    const double top = std::min(s.header_z, 2.0) - 0.01;
    const double sy = s.leaf_far_side ? 1.0 : -1.0;  // the side the leaves open into
    if (s.leaf_open_deg == 90.0) {
      const double y0 = s.leaf_far_side ? 0.0 : -leaf_width;
      const double y1 = s.leaf_far_side ? leaf_width : 0.0;
      if (s.leaf == DoorScene::Leaf::kLeft || both) {
        boxes.push_back(MakeBox(-half, y0, 0.01, -half + s.leaf_thickness, y1, top));
      }
      if (s.leaf == DoorScene::Leaf::kRight || both) {
        boxes.push_back(MakeBox(half - s.leaf_thickness, y0, 0.01, half, y1, top));
      }
    } else {
      // The leaf's inner face runs from the hinge edge at open_deg from the wall; 1 cm boxes
      // stand along it, their corners on the face, in rows filling the leaf's thickness.
      const double a = s.leaf_open_deg * std::numbers::pi / 180.0;
      const double step = 0.01, r = step / 2;
      for (const int hinge : {-1, +1}) {
        const bool built = hinge < 0 ? (s.leaf == DoorScene::Leaf::kLeft || both)
                                     : (s.leaf == DoorScene::Leaf::kRight || both);
        if (!built) continue;
        // Along the leaf from the hinge (-hinge: toward the opening's middle), and the normal
        // of its inner face pointing away from the opening.
        const Eigen::Vector2d d(-hinge * std::cos(a), sy * std::sin(a));
        const Eigen::Vector2d out(hinge * std::sin(a), sy * std::cos(a));
        for (double u = r; u < leaf_width; u += step) {
          for (double o = r * std::numbers::sqrt2; o < s.leaf_thickness; o += step) {
            const Eigen::Vector2d c = Eigen::Vector2d(hinge * half, 0) + u * d + o * out;
            boxes.push_back(MakeBox(c.x() - r, c.y() - r, 0.01, c.x() + r, c.y() + r, top));
          }
        }
      }
    }
  }
  if (s.far_wall > 0) boxes.push_back(MakeBox(-l, s.far_wall, 0, l, s.far_wall + 0.1, h));
  boxes.insert(boxes.end(), s.extras.begin(), s.extras.end());
  return boxes;
}

}  // namespace

TrueDoor Truth(const DoorScene& s) {
  double left = -s.width / 2, right = s.width / 2;
  // A square leaf of this scene stands inside the opening by its thickness; an angled one keeps
  // its inner face on the hinge edge.
  const bool inside = s.leaf_open_deg == 90.0;
  if (inside && (s.leaf == DoorScene::Leaf::kLeft || s.leaf == DoorScene::Leaf::kBoth)) {
    left += s.leaf_thickness;
  }
  if (inside && (s.leaf == DoorScene::Leaf::kRight || s.leaf == DoorScene::Leaf::kBoth)) {
    right -= s.leaf_thickness;
  }
  return {Eigen::Vector2d(left, 0), Eigen::Vector2d(right, 0), right - left};
}

std::vector<Box> Bookshelf(double x_min, double x_max, double depth, double height) {
  return {MakeBox(x_min, -depth, 0, x_max, 0, height)};
}

std::vector<Box> CoatRack(double x, double y) {
  return {
      MakeBox(x - 0.025, y - 0.025, 0, x + 0.025, y + 0.025, 1.75),  // pole
      MakeBox(x - 0.20, y - 0.20, 0, x + 0.20, y + 0.20, 0.03),      // base
      MakeBox(x - 0.20, y - 0.02, 1.60, x + 0.20, y + 0.02, 1.64),   // hooks
      MakeBox(x - 0.25, y - 0.12, 0.90, x + 0.25, y - 0.03, 1.60),   // a coat
  };
}

std::vector<Box> Desk(double x_min, double x_max, double y_min, double y_max, double top_z) {
  std::vector<Box> boxes{MakeBox(x_min, y_min, top_z - 0.03, x_max, y_max, top_z)};
  for (const double x : {x_min, x_max - 0.05}) {
    for (const double y : {y_min, y_max - 0.05}) {
      boxes.push_back(MakeBox(x, y, 0, x + 0.05, y + 0.05, top_z - 0.03));
    }
  }
  return boxes;
}

GeneratedCloud Generate(const DoorScene& scene, const View& view, const CloudSettings& cs) {
  perception::testing::Scene world;
  world.floor = cs.floor;
  world.boxes = SceneBoxes(scene);

  const double angle = view.angle_deg * std::numbers::pi / 180.0;
  const double x = view.distance * std::sin(angle), y = -view.distance * std::cos(angle);
  const double yaw = std::atan2(-y, -x) + view.yaw_offset_deg * std::numbers::pi / 180.0;
  const Eigen::Isometry3d scene_T_base = perception::testing::ChairPose(x, y, yaw);
  const Eigen::Isometry3d scene_T_camera = scene_T_base * cs.mount.base_T_camera();
  const Eigen::Isometry3d base_T_scene = scene_T_base.inverse();

  GeneratedCloud out;
  out.base_T_scene = base_T_scene;
  std::mt19937 rng(cs.seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  const CameraIntrinsics& k = cs.intrinsics;
  const Eigen::Vector3d o = scene_T_camera.translation();
  for (int v = 0; v < k.height; v += cs.stride) {
    for (int u = 0; u < k.width; u += cs.stride) {
      const Eigen::Vector3d d =
          scene_T_camera.linear() * Eigen::Vector3d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
      double depth = perception::testing::CastRay(world, o, d);
      if (!(depth >= k.min_range && depth <= k.max_range)) continue;
      depth += cs.noise_per_m * depth * unit(rng);
      out.points.push_back((base_T_scene * (o + d * depth)).cast<float>());
    }
  }
  const TrueDoor truth = Truth(scene);
  auto to_base = [&](const Eigen::Vector2d& p) {
    return (base_T_scene * Eigen::Vector3d(p.x(), p.y(), 0)).head<2>().cast<float>().eval();
  };
  out.true_left = to_base(truth.left);
  out.true_right = to_base(truth.right);
  out.true_width = truth.width;
  return out;
}

std::vector<Eigen::Vector3f> VoxelCentroids(const std::vector<Eigen::Vector3f>& points,
                                            double leaf) {
  std::map<std::tuple<long, long, long>, std::pair<Eigen::Vector3d, int>> voxels;
  for (const Eigen::Vector3f& p : points) {
    auto& [sum, n] =
        voxels[{std::lround(std::floor(p.x() / leaf)), std::lround(std::floor(p.y() / leaf)),
                std::lround(std::floor(p.z() / leaf))}];
    if (n == 0) sum.setZero();
    sum += p.cast<double>();
    ++n;
  }
  std::vector<Eigen::Vector3f> out;
  out.reserve(voxels.size());
  for (const auto& [key, value] : voxels) out.push_back((value.first / value.second).cast<float>());
  return out;
}

}  // namespace autochair::nav::doors::testing
