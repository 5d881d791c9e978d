#pragma once

// Synthetic doorways for the door detector's tests: a wall with an opening (and leaves,
// headers, furniture) as boxes, seen by the project's default depth camera on the chair, by
// casting one ray per pixel at decimation 4 with depth noise of a fixed seed. Occlusion, point
// density and field of view are thus a camera's, not a grid's.

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "nav/core/camera_model.h"
#include "tests/nav/perception/reference_test_scene.h"

namespace autochair::nav::doors::testing {

using perception::testing::Box;

// A doorway in its own frame: the wall's face is the line y = 0, the chair's side y < 0, the
// opening between the jambs at x = -width / 2 and x = +width / 2. Metres.
struct DoorScene {
  enum class Leaf { kNone, kLeft, kRight, kBoth };

  double width = 0.90;            // between the jambs
  bool opening = true;            // false: the wall runs on unbroken (no door at all)
  double wall_half_length = 3.0;  // wall extent either side of the opening's centre
  double wall_thickness = 0.12;
  double wall_height = 2.5;
  double header_z = 2.03;   // underside of the header over the opening
  Leaf leaf = Leaf::kNone;  // leaves hinged at a jamb, open toward the chair
  double leaf_thickness = 0.04;
  // How far the leaves are open, degrees from closed: 90 stands square to the wall, less leans
  // over the opening (built as a chain of 1 cm boxes, the test scene having no rotated ones).
  double leaf_open_deg = 90.0;
  bool leaf_far_side = false;  // true: the leaves open away from the chair (y > 0)
  double far_wall = 2.5;       // the far room's wall at this y (0 = none)
  std::vector<Box> extras;     // furniture, in this frame
};

// The clear opening in the scene's frame: an open leaf stands inside it by its thickness.
struct TrueDoor {
  Eigen::Vector2d left;  // as seen from the chair's side: the smaller x
  Eigen::Vector2d right;
  double width = 0.0;
};
TrueDoor Truth(const DoorScene& scene);

// Furniture, in the scene's frame.
std::vector<Box> Bookshelf(double x_min, double x_max, double depth = 0.30, double height = 1.80);
std::vector<Box> CoatRack(double x, double y);  // pole, base, hooks and a hanging coat
std::vector<Box> Desk(double x_min, double x_max, double y_min, double y_max, double top_z = 0.75);

// Where the chair stands: `distance` from its axle to the opening's centre, `angle_deg` off
// the opening's axis (positive: to the right of the opening, +x), turned to face the centre
// plus `yaw_offset_deg`.
struct View {
  double distance = 2.0;
  double angle_deg = 0.0;
  double yaw_offset_deg = 0.0;
};

struct CloudSettings {
  CameraIntrinsics intrinsics;  // defaults: 512 x 424, 0.5..4.5 m
  CameraMount mount;            // defaults: 1.2 m high, pitched 25 degrees down
  int stride = 2;               // pixel stride in both directions (decimation 4)
  double noise_per_m = 0.003;   // depth noise standard deviation per metre of depth
  bool floor = false;           // the obstacle cloud has no floor; true adds it
  std::uint32_t seed = 7;
};

// The scene's cloud in the chair's base frame, and the truth in that frame.
struct GeneratedCloud {
  std::vector<Eigen::Vector3f> points;
  Eigen::Isometry3d base_T_scene = Eigen::Isometry3d::Identity();
  Eigen::Vector2f true_left = Eigen::Vector2f::Zero();
  Eigen::Vector2f true_right = Eigen::Vector2f::Zero();
  double true_width = 0.0;
};
GeneratedCloud Generate(const DoorScene& scene, const View& view,
                        const CloudSettings& settings = {});

// One point per occupied voxel of edge `leaf` (the centroid), as perception outputs it.
std::vector<Eigen::Vector3f> VoxelCentroids(const std::vector<Eigen::Vector3f>& points,
                                            double leaf);

}  // namespace autochair::nav::doors::testing
