// Camera-mount calibration on frames of the simulated Kinect v2 (axial noise, flying pixels,
// 1 mm steps) for known mounts: the floor gives the height, pitch and roll, a wall faced squarely
// the yaw. The nominal mount handed to the calibration is the default one, not the truth.
#include "nav/perception/mount_calibration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "hw/sim/camera/depth_camera.h"
#include "hw/sim/scene.h"
#include "hw/sim/world.h"
#include "nav/core/angle.h"

namespace autochair::nav::perception {
namespace {

// Open floor (the floor is unbounded), plus optional walls.
hw::sim::World OpenFloor() {
  hw::sim::World world;
  world.name = "open floor";
  return world;
}

hw::sim::Wall WallSegment(Eigen::Vector2d from, Eigen::Vector2d to) {
  hw::sim::Wall wall;
  wall.from = from;
  wall.to = to;
  return wall;
}

// A wall across the chair's path: its face at x = face_x (base frame of a chair at the origin
// facing +x), 8 m wide.
hw::sim::World WallAhead(double face_x) {
  hw::sim::World world = OpenFloor();
  const double centre = face_x + 0.06;  // half the 0.12 m thickness
  world.walls.push_back(WallSegment({centre, -4.0}, {centre, 4.0}));
  return world;
}

CameraMount Mount(double z, double pitch_deg, double roll_deg, double yaw_deg = 0.0) {
  CameraMount m;
  m.z = z;
  m.pitch_deg = pitch_deg;
  m.roll_deg = roll_deg;
  m.yaw_deg = yaw_deg;
  return m;
}

// `count` frames of a chair at the origin facing +x, the camera at `truth`, Kinect noise on.
std::vector<RgbdFrame> Frames(const hw::sim::World& world, const CameraMount& truth, int count,
                              std::uint64_t seed = 11) {
  hw::sim::DepthCameraOptions options;
  options.mount = truth;
  options.render_rgb = false;
  const hw::sim::DepthCamera camera(hw::sim::BuildScene(world), options);
  std::vector<RgbdFrame> frames;
  for (int i = 0; i < count; ++i) {
    const Time stamp = TimeFromSeconds(0.1 * i);
    frames.push_back(
        camera.Render(Pose2(0, 0, 0), {}, stamp, seed, static_cast<std::uint64_t>(i)).frame);
  }
  return frames;
}

const CameraIntrinsics kIntrinsics;  // the simulated camera's (Kinect v2 defaults)
const CameraMount kNominal;          // 1.20 m, 25 degrees down, level

TEST(MountCalibrationTest, UpVectorMatchesTheMountConvention) {
  for (const CameraMount& m : {Mount(1.2, 25, 0), Mount(0.9, 10, -5), Mount(1.3, 30, 5, 40)}) {
    const Eigen::Vector3d expected =
        m.base_T_camera().linear().transpose() * Eigen::Vector3d::UnitZ();
    EXPECT_LT((UpInCamera(m.pitch_deg, m.roll_deg) - expected).norm(), 1e-12);
    double pitch = 0, roll = 0;
    PitchRollFromUp(expected, pitch, roll);
    EXPECT_NEAR(pitch, m.pitch_deg, 1e-9);
    EXPECT_NEAR(roll, m.roll_deg, 1e-9);
    // A wall faced squarely: its normal, towards the chair, is base -x.
    const Eigen::Vector3d wall = m.base_T_camera().linear().transpose() * -Eigen::Vector3d::UnitX();
    EXPECT_NEAR(YawFromWallNormal(wall, m.pitch_deg, m.roll_deg), m.yaw_deg, 1e-9);
  }
}

struct KnownMount {
  double z, pitch_deg, roll_deg;
};

TEST(MountCalibrationTest, KnownMountsOnOpenFloor) {
  // Heights 0.9-1.3 m, 10-30 degrees down, rolled -5..5 degrees; the nominal mount is the
  // default (1.20 m, 25 degrees, level), up to 15 degrees and 30 cm away from the truth.
  const std::vector<KnownMount> mounts = {
      {0.90, 10, -5}, {0.90, 30, 5},   {1.00, 15, -2}, {1.10, 20, 0},
      {1.20, 25, 2},  {1.25, 28, 4.5}, {1.30, 10, 3},  {1.30, 30, -4},
  };
  const hw::sim::World world = OpenFloor();
  for (const KnownMount& k : mounts) {
    const CameraMount truth = Mount(k.z, k.pitch_deg, k.roll_deg);
    const auto result = CalibrateMount(Frames(world, truth, 5), kIntrinsics, kNominal, {});
    ASSERT_TRUE(result.ok()) << result.status().ToString();
    const double dh = result->height.value - k.z;
    const double dp = result->pitch_deg.value - k.pitch_deg;
    const double dr = result->roll_deg.value - k.roll_deg;
    std::printf(
        "mount z=%.2f pitch=%.1f roll=%.1f: error height %+.2f mm (sigma %.2f), pitch %+.3f deg "
        "(sigma %.3f), roll %+.3f deg (sigma %.3f); %d floor points, RMS %.1f mm\n",
        k.z, k.pitch_deg, k.roll_deg, 1000 * dh, 1000 * result->height.sigma, dp,
        result->pitch_deg.sigma, dr, result->roll_deg.sigma, result->floor_inliers,
        1000 * result->floor_rms_residual);
    EXPECT_LE(std::abs(dh), 0.01) << k.z << " " << k.pitch_deg << " " << k.roll_deg;
    EXPECT_LE(std::abs(dp), 0.5) << k.z << " " << k.pitch_deg << " " << k.roll_deg;
    EXPECT_LE(std::abs(dr), 0.5) << k.z << " " << k.pitch_deg << " " << k.roll_deg;
    EXPECT_EQ(result->per_frame.size(), 5u);
    EXPECT_GE(result->floor_inliers, 1000);
    EXPECT_LT(result->floor_rms_residual, 0.02);
    // Uncertainties are reported and small next to the tolerances.
    EXPECT_GT(result->height.sigma, 0.0);
    EXPECT_LT(result->height.sigma, 0.005);
    EXPECT_GT(result->pitch_deg.spread, 0.0);
    EXPECT_LT(result->pitch_deg.sigma, 0.25);
    EXPECT_LT(result->roll_deg.sigma, 0.25);
    // Open floor: no wall, so no yaw, said why; the mount keeps the nominal x, y and yaw.
    EXPECT_FALSE(result->has_yaw);
    EXPECT_NE(result->yaw_problem.find("no wall"), std::string::npos) << result->yaw_problem;
    EXPECT_DOUBLE_EQ(result->mount.x, kNominal.x);
    EXPECT_DOUBLE_EQ(result->mount.yaw_deg, kNominal.yaw_deg);
    EXPECT_DOUBLE_EQ(result->mount.z, result->height.value);
  }
}

TEST(MountCalibrationTest, FurnitureOnTheFloorIsNotTheFloor) {
  // A large table top right ahead (0.74 m high), a low box and a person. Seen from 1.30 m at
  // 15 degrees the table top is the largest level surface in view: it is set aside as too high
  // for the floor, and the floor around the furniture is found.
  hw::sim::World world = OpenFloor();
  hw::sim::Box top;
  top.center = {1.7, 0.0};
  top.size = {1.2, 2.4};
  top.z_bottom = 0.70;
  top.z_top = 0.74;
  world.boxes.push_back(top);
  for (const double x : {1.15, 2.25}) {
    for (const double y : {-1.15, 1.15}) {
      hw::sim::Cylinder leg;
      leg.center = {x, y};
      leg.radius = 0.03;
      leg.z_top = 0.70;
      world.cylinders.push_back(leg);
    }
  }
  hw::sim::Box crate;
  crate.center = {1.2, -1.6};
  crate.size = {0.5, 0.5};
  crate.z_top = 0.45;
  world.boxes.push_back(crate);
  hw::sim::Cylinder person;
  person.center = {2.8, 1.2};
  person.radius = 0.25;
  person.z_top = 1.75;
  world.cylinders.push_back(person);
  for (const KnownMount& k : std::vector<KnownMount>{{1.2, 25, 0}, {1.0, 30, -3}, {1.3, 15, 4}}) {
    const auto result = CalibrateMount(Frames(world, Mount(k.z, k.pitch_deg, k.roll_deg), 3),
                                       kIntrinsics, kNominal, {});
    ASSERT_TRUE(result.ok()) << result.status().ToString();
    std::printf(
        "furniture, mount z=%.2f pitch=%.1f roll=%.1f: error height %+.2f mm, pitch "
        "%+.3f deg, roll %+.3f deg; %d floor points\n",
        k.z, k.pitch_deg, k.roll_deg, 1000 * (result->height.value - k.z),
        result->pitch_deg.value - k.pitch_deg, result->roll_deg.value - k.roll_deg,
        result->floor_inliers);
    EXPECT_NEAR(result->height.value, k.z, 0.01);
    EXPECT_NEAR(result->pitch_deg.value, k.pitch_deg, 0.5);
    EXPECT_NEAR(result->roll_deg.value, k.roll_deg, 0.5);
  }
}

TEST(MountCalibrationTest, OneFrameGivesTheFitsOwnUncertainty) {
  const CameraMount truth = Mount(1.1, 22, -3);
  const auto result = CalibrateMount(Frames(OpenFloor(), truth, 1), kIntrinsics, kNominal, {});
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  EXPECT_NEAR(result->height.value, 1.1, 0.01);
  EXPECT_NEAR(result->pitch_deg.value, 22, 0.5);
  EXPECT_NEAR(result->roll_deg.value, -3, 0.5);
  EXPECT_EQ(result->height.spread, 0.0);
  EXPECT_GT(result->height.sigma, 0.0);
  EXPECT_DOUBLE_EQ(result->height.sigma, result->height.fit_sigma);
}

TEST(MountCalibrationTest, WallFacedSquarelyGivesTheYaw) {
  const hw::sim::World world = WallAhead(3.0);
  for (const double yaw : {0.0, 4.0, -6.0, 12.0}) {
    const CameraMount truth = Mount(1.15, 20, 2, yaw);
    const auto result = CalibrateMount(Frames(world, truth, 5), kIntrinsics, kNominal, {});
    ASSERT_TRUE(result.ok()) << result.status().ToString();
    ASSERT_TRUE(result->has_yaw) << result->yaw_problem;
    const double dy = result->yaw_deg.value - yaw;
    std::printf(
        "wall ahead, yaw %.1f: error yaw %+.3f deg (sigma %.3f), height %+.2f mm, pitch "
        "%+.3f deg, roll %+.3f deg; %d wall points, RMS %.1f mm\n",
        yaw, dy, result->yaw_deg.sigma, 1000 * (result->height.value - 1.15),
        result->pitch_deg.value - 20, result->roll_deg.value - 2, result->wall_inliers,
        1000 * result->wall_rms_residual);
    EXPECT_LE(std::abs(dy), 1.0) << yaw;
    EXPECT_NEAR(result->height.value, 1.15, 0.01) << yaw;
    EXPECT_NEAR(result->pitch_deg.value, 20, 0.5) << yaw;
    EXPECT_NEAR(result->roll_deg.value, 2, 0.5) << yaw;
    EXPECT_GE(result->wall_inliers, 1000);
    EXPECT_DOUBLE_EQ(result->mount.yaw_deg, result->yaw_deg.value);
  }
}

TEST(MountCalibrationTest, OnlyASideWallGivesNoYaw) {
  // A wall along the chair's left, 1.5 m away: vertical, but 90 degrees off the view.
  hw::sim::World world = OpenFloor();
  world.walls.push_back(WallSegment({-1.0, 1.56}, {6.0, 1.56}));
  const auto result =
      CalibrateMount(Frames(world, Mount(1.2, 20, 0, 0), 3), kIntrinsics, kNominal, {});
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  EXPECT_FALSE(result->has_yaw);
  EXPECT_FALSE(result->yaw_problem.empty());
  EXPECT_NEAR(result->height.value, 1.2, 0.01);
  EXPECT_NEAR(result->pitch_deg.value, 20, 0.5);
}

TEST(MountCalibrationTest, SkyOnlyIsTooFewFloorPoints) {
  // Looking 20 degrees up over open floor: nothing within range.
  const auto result =
      CalibrateMount(Frames(OpenFloor(), Mount(1.2, -20, 0), 3), kIntrinsics, kNominal, {});
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.status().code(), "too_few_floor_points") << result.status().ToString();
}

TEST(MountCalibrationTest, WallFillingTheViewIsFloorNotFound) {
  // A wall 0.6 m in front of a camera looking 10 degrees down: no floor pixel at all, but many
  // points below the camera.
  const auto result =
      CalibrateMount(Frames(WallAhead(0.9), Mount(1.2, 10, 0), 3), kIntrinsics, kNominal, {});
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.status().code(), "floor_not_found") << result.status().ToString();
}

TEST(MountCalibrationTest, FramesOfTheWrongSizeAreRefused) {
  std::vector<RgbdFrame> frames = Frames(OpenFloor(), kNominal, 2);
  frames[1].depth_mm.resize(100);
  auto result = CalibrateMount(frames, kIntrinsics, kNominal, {});
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.status().code(), "frame_size_mismatch");
  // Intrinsics of another camera than the frames'.
  CameraIntrinsics other = kIntrinsics;
  other.width = 640;
  other.height = 480;
  other.cx = 319.5;
  other.cy = 239.5;
  result = CalibrateMount(Frames(OpenFloor(), kNominal, 1), other, kNominal, {});
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.status().code(), "frame_size_mismatch");
}

TEST(MountCalibrationTest, BadInputsAreTypedFailures) {
  EXPECT_EQ(CalibrateMount({}, kIntrinsics, kNominal, {}).status().code(), "no_frames");
  MountCalibrationOptions bad;
  bad.min_range = 3.0;
  bad.max_range = 2.0;
  const std::vector<RgbdFrame> frames = Frames(OpenFloor(), kNominal, 1);
  EXPECT_EQ(CalibrateMount(frames, kIntrinsics, kNominal, bad).status().code(), "invalid_config");
  bad = {};
  bad.decimation = 0;  // out of range (code-built options are range-checked too)
  EXPECT_EQ(CalibrateMount(frames, kIntrinsics, kNominal, bad).status().code(), "invalid_config");
  CameraMount nan_mount;
  nan_mount.pitch_deg = std::nan("");
  EXPECT_EQ(CalibrateMount(frames, kIntrinsics, nan_mount, {}).status().code(), "invalid_config");
}

TEST(MountCalibrationTest, SomeFramesWithoutFloorAreRejectedNotFatal) {
  // 4 good frames and 1 empty one (camera covered): the 4 give the mount, the 5th is listed.
  const CameraMount truth = Mount(1.05, 18, 1);
  std::vector<RgbdFrame> frames = Frames(OpenFloor(), truth, 5);
  std::fill(frames[2].depth_mm.begin(), frames[2].depth_mm.end(), 0);
  const auto result = CalibrateMount(frames, kIntrinsics, kNominal, {});
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  EXPECT_EQ(result->per_frame.size(), 4u);
  ASSERT_EQ(result->rejected.size(), 1u);
  EXPECT_NE(result->rejected[0].find("too_few_floor_points"), std::string::npos);
  EXPECT_NEAR(result->height.value, 1.05, 0.01);
  // Most frames empty: a failure.
  for (int i : {0, 1, 3}) std::fill(frames[i].depth_mm.begin(), frames[i].depth_mm.end(), 0);
  EXPECT_EQ(CalibrateMount(frames, kIntrinsics, kNominal, {}).status().code(),
            "too_few_floor_points");
}

TEST(MountCalibrationTest, AFrameThatDisagreesIsSetAside) {
  // Four frames at one mount, one after a bump (3 cm lower, 2 degrees more pitch).
  const CameraMount truth = Mount(1.1, 20, 1);
  std::vector<RgbdFrame> frames = Frames(OpenFloor(), truth, 4);
  frames.push_back(Frames(OpenFloor(), Mount(1.07, 22, 1), 1, 12).front());
  frames.back().sequence = 99;
  auto result = CalibrateMount(frames, kIntrinsics, kNominal, {});
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  EXPECT_EQ(result->per_frame.size(), 4u);
  ASSERT_EQ(result->rejected.size(), 1u);
  EXPECT_NE(result->rejected[0].find("frame 99"), std::string::npos) << result->rejected[0];
  EXPECT_NE(result->rejected[0].find("disagrees"), std::string::npos) << result->rejected[0];
  EXPECT_NEAR(result->height.value, 1.1, 0.002);
  EXPECT_NEAR(result->pitch_deg.value, 20, 0.1);
  // Two and two and one: no majority.
  frames = Frames(OpenFloor(), truth, 2);
  for (const auto& f : Frames(OpenFloor(), Mount(1.2, 25, 1), 2, 13)) frames.push_back(f);
  frames.push_back(Frames(OpenFloor(), Mount(0.95, 12, -3), 1, 14).front());
  result = CalibrateMount(frames, kIntrinsics, kNominal, {});
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.status().code(), "frames_disagree");
}

TEST(MountCalibrationTest, WallsThatDisagreeGiveTheMajorityYawOrNone) {
  const hw::sim::World world = WallAhead(3.0);
  auto frames_at = [&](double yaw, int count, std::uint64_t seed) {
    return Frames(world, Mount(1.2, 22, 0, yaw), count, seed);
  };
  std::vector<RgbdFrame> frames = frames_at(0, 3, 21);
  for (const auto& f : frames_at(8, 2, 22)) frames.push_back(f);
  auto result = CalibrateMount(frames, kIntrinsics, kNominal, {});
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  ASSERT_TRUE(result->has_yaw) << result->yaw_problem;
  EXPECT_NEAR(result->yaw_deg.value, 0.0, 0.2);
  EXPECT_EQ(result->yaw_deg.frames, 3);
  // 0, 0, 8, 8, -8: the median's two are not a majority of five.
  frames = frames_at(0, 2, 23);
  for (const auto& f : frames_at(8, 2, 24)) frames.push_back(f);
  for (const auto& f : frames_at(-8, 1, 25)) frames.push_back(f);
  result = CalibrateMount(frames, kIntrinsics, kNominal, {});
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  EXPECT_FALSE(result->has_yaw);
  EXPECT_NE(result->yaw_problem.find("disagree"), std::string::npos) << result->yaw_problem;
  EXPECT_DOUBLE_EQ(result->mount.yaw_deg, kNominal.yaw_deg);
}

TEST(MountCalibrationTest, SameFramesSameAnswer) {
  const std::vector<RgbdFrame> frames = Frames(WallAhead(2.5), Mount(1.2, 24, -1, 3), 2);
  const auto a = CalibrateMount(frames, kIntrinsics, kNominal, {});
  const auto b = CalibrateMount(frames, kIntrinsics, kNominal, {});
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->height.value, b->height.value);
  EXPECT_EQ(a->pitch_deg.value, b->pitch_deg.value);
  EXPECT_EQ(a->roll_deg.value, b->roll_deg.value);
  EXPECT_EQ(a->yaw_deg.value, b->yaw_deg.value);
}

}  // namespace
}  // namespace autochair::nav::perception
