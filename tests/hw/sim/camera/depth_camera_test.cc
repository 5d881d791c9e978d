#include "hw/sim/camera/depth_camera.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <set>
#include <tuple>

#include "hw/sim/camera/sensor_model.h"
#include "hw/sim/camera/surface_texture.h"
#include "tests/hw/sim/camera/camera_test_scenes.h"

namespace autochair::hw::sim {
namespace {

using testing::BackProject;
using testing::BoxSolid;
using testing::CylinderSolid;
using testing::FacingWall;
using testing::LevelCamera;
using testing::PixelIndex;
using testing::Project;
using testing::Projection;
using testing::WallSolid;

const nav::Pose2 kOrigin(0, 0, 0);
constexpr std::uint64_t kSeed = 42;

SimCameraFrame RenderAt(const DepthCamera& camera, const nav::Pose2& pose,
                        const std::vector<SolidCylinder>& dynamic = {}, std::uint64_t seed = kSeed,
                        std::uint64_t sequence = 0) {
  return camera.Render(pose, dynamic, nav::TimeFromSeconds(0.1 * sequence), seed, sequence);
}

// Mean and standard deviation of the non-zero depths (m) in a pixel window centred on the image.
struct WindowStats {
  double mean = 0;
  double stddev = 0;
  int valid = 0;
  int total = 0;
};
WindowStats CentreStats(const SimCameraFrame& f, int half) {
  const int cu = f.frame.intrinsics.width / 2;
  const int cv = f.frame.intrinsics.height / 2;
  double sum = 0, sum2 = 0;
  WindowStats s;
  for (int v = cv - half; v < cv + half; ++v) {
    for (int u = cu - half; u < cu + half; ++u) {
      ++s.total;
      const std::uint16_t mm = f.frame.depth_mm[PixelIndex(f, u, v)];
      if (mm == 0) continue;
      ++s.valid;
      sum += mm / 1000.0;
      sum2 += (mm / 1000.0) * (mm / 1000.0);
    }
  }
  if (s.valid > 0) {
    s.mean = sum / s.valid;
    s.stddev = std::sqrt(std::max(0.0, sum2 / s.valid - s.mean * s.mean));
  }
  return s;
}

TEST(DepthCameraTest, FrameHasTheKinectGeometryAndRegisteredColour) {
  Scene scene;
  scene.boxes.push_back(FacingWall(2.3, 0));
  const DepthCamera camera(scene, DepthCameraOptions{});
  const SimCameraFrame f = RenderAt(camera, kOrigin);
  EXPECT_EQ(f.frame.intrinsics.width, 512);
  EXPECT_EQ(f.frame.intrinsics.height, 424);
  EXPECT_DOUBLE_EQ(f.frame.intrinsics.fx, 365.0);
  EXPECT_TRUE(f.frame.HasConsistentSize());
  EXPECT_EQ(f.frame.rgb.size(), 3u * 512 * 424);
  EXPECT_EQ(f.labels.size(), 512u * 424);
  EXPECT_EQ(f.true_depth_m.size(), 512u * 424);
  EXPECT_EQ(f.frame.sequence, 0u);

  DepthCameraOptions no_rgb;
  no_rgb.render_rgb = false;
  const SimCameraFrame g = RenderAt(DepthCamera(scene, no_rgb), kOrigin);
  EXPECT_TRUE(g.frame.rgb.empty());
  EXPECT_TRUE(g.frame.HasConsistentSize());
  // The depth pipeline does not depend on whether colour is rendered.
  EXPECT_EQ(f.frame.depth_mm, g.frame.depth_mm);
  EXPECT_EQ(f.labels, g.labels);
}

TEST(DepthCameraTest, WallAtKnownDistanceHasTheModelsNoise) {
  // Level camera 0.30 m ahead of the axle: a wall face at x = 2.3 is at optical depth 2.0.
  Scene scene;
  scene.boxes.push_back(FacingWall(2.3, 0));
  const DepthCamera camera(scene, LevelCamera());
  const SimCameraFrame f = RenderAt(camera, kOrigin);
  const WindowStats s = CentreStats(f, 100);
  EXPECT_EQ(s.valid, s.total);
  EXPECT_NEAR(s.mean, 2.0, 0.002);
  const double sigma = AxialNoiseSigma(2.0);  // 6.1 mm
  EXPECT_NEAR(s.stddev, sigma, 0.1 * sigma);
  const std::size_t c = PixelIndex(f, 256, 212);
  EXPECT_EQ(f.labels[c], HitClass::kWall);
  EXPECT_NEAR(f.true_depth_m[c], 2.0, 1e-5);

  // Without noise the depth is exact to the millimetre.
  const DepthCamera exact(scene, LevelCamera(false, false, false));
  const WindowStats e = CentreStats(RenderAt(exact, kOrigin), 100);
  EXPECT_DOUBLE_EQ(e.mean, 2.0);
  EXPECT_DOUBLE_EQ(e.stddev, 0.0);
}

TEST(DepthCameraTest, FarWallIsNoisierAsTheModelSays) {
  Scene scene;
  scene.boxes.push_back(FacingWall(4.3, 0));  // 4.0 m optical depth
  const DepthCamera camera(scene, LevelCamera());
  const WindowStats s = CentreStats(RenderAt(camera, kOrigin), 100);
  EXPECT_NEAR(s.mean, 4.0, 0.004);
  const double sigma = AxialNoiseSigma(4.0);  // 25.8 mm
  EXPECT_NEAR(s.stddev, sigma, 0.1 * sigma);
}

TEST(DepthCameraTest, PitchedCameraSeesTheFloorAndTheWallWhereTheyAre) {
  // Default mount (25 degrees down): back-projected depths land on the floor (z = 0) and on
  // the wall face (x = 3.0).
  Scene scene;
  scene.boxes.push_back(FacingWall(3.0, 0));
  const DepthCamera camera(scene, DepthCameraOptions{});
  const nav::Pose2 pose(0, 0, 0);
  const SimCameraFrame f = RenderAt(camera, pose);
  int floor = 0, wall = 0;
  double floor_err = 0, wall_err = 0;
  for (int v = 0; v < 424; v += 3) {
    for (int u = 0; u < 512; u += 3) {
      const std::size_t i = PixelIndex(f, u, v);
      if (f.frame.depth_mm[i] == 0) continue;
      const Eigen::Vector3d p = BackProject(camera, pose, u, v, f.frame.depth_mm[i] / 1000.0);
      const Eigen::Vector3d t = BackProject(camera, pose, u, v, f.true_depth_m[i]);
      if (f.labels[i] == HitClass::kFloor) {
        ++floor;
        EXPECT_NEAR(t.z(), 0.0, 1e-6);
        floor_err += std::abs(p.z());
      } else if (f.labels[i] == HitClass::kWall) {
        ++wall;
        EXPECT_NEAR(t.x(), 3.0, 1e-6);
        wall_err += std::abs(p.x() - 3.0);
      }
    }
  }
  EXPECT_GT(floor, 1000);
  EXPECT_GT(wall, 1000);
  EXPECT_LT(floor_err / floor, 0.02);  // mean noise-induced error, m
  EXPECT_LT(wall_err / wall, 0.03);
  // The chair turned round sees no wall (it lies behind it now).
  const SimCameraFrame g = RenderAt(camera, nav::Pose2(0, 0, M_PI));
  EXPECT_EQ(std::count(g.labels.begin(), g.labels.end(), HitClass::kWall), 0);
}

TEST(DepthCameraTest, RangeLimitsZeroTooNearAndTooFar) {
  const DepthCameraOptions options = LevelCamera();
  {
    Scene scene;
    scene.boxes.push_back(FacingWall(0.3 + 0.40, 0));  // 0.40 m: closer than 0.5 m
    const SimCameraFrame f = RenderAt(DepthCamera(scene, options), kOrigin);
    EXPECT_EQ(std::count(f.frame.depth_mm.begin(), f.frame.depth_mm.end(), 0), 512 * 424);
    const std::size_t c = PixelIndex(f, 256, 212);
    EXPECT_EQ(f.labels[c], HitClass::kWall);  // the truth still says what is there
    EXPECT_NEAR(f.true_depth_m[c], 0.40, 1e-5);
  }
  {
    Scene scene;
    scene.boxes.push_back(FacingWall(0.3 + 4.8, 0));  // 4.8 m: beyond 4.5 m
    const SimCameraFrame f = RenderAt(DepthCamera(scene, options), kOrigin);
    for (int v = 0; v < 212; ++v) {  // upper half: only the wall is in view
      for (int u = 0; u < 512; ++u) {
        const std::size_t i = PixelIndex(f, u, v);
        ASSERT_EQ(f.frame.depth_mm[i], 0);
        ASSERT_EQ(f.labels[i], HitClass::kNothing);
        ASSERT_EQ(f.true_depth_m[i], 0.0f);
      }
    }
    // The floor (lower half, from 2.07 m on) returns up to 4.5 m and never beyond.
    int floor = 0;
    for (std::size_t i = 0; i < f.frame.depth_mm.size(); ++i) {
      if (f.frame.depth_mm[i] == 0) continue;
      EXPECT_GE(f.frame.depth_mm[i], 500);
      EXPECT_LE(f.frame.depth_mm[i], 4500);
      floor += f.labels[i] == HitClass::kFloor;
    }
    EXPECT_GT(floor, 20000);
  }
  {
    Scene scene;
    scene.boxes.push_back(FacingWall(0.3 + 0.6, 0));  // 0.6 m: in range
    const WindowStats s = CentreStats(RenderAt(DepthCamera(scene, options), kOrigin), 50);
    EXPECT_EQ(s.valid, s.total);
  }
}

TEST(DepthCameraTest, OpenDoorLeafIsSeenWhereItStands) {
  // A wall along x = 3 with a 0.9 m door; the leaf hinged at the left edge stands at 90
  // degrees into side "+" (toward -x, where the chair is): x in [2.1, 3.0], y in [-0.49, -0.45].
  Scene scene;
  scene.boxes.push_back(WallSolid({3.0, -6}, {3.0, -0.49}, 0));
  scene.boxes.push_back(WallSolid({3.0, 0.49}, {3.0, 6}, 1));
  Door door;
  door.name = "A";
  door.left = {3.0, -0.45};
  door.right = {3.0, 0.45};
  door.jambs = DoorJambs{};
  door.leaf = DoorLeaf{};
  for (SolidBox& b : DoorSolids(door, WorldDefaults{}, 2)) scene.boxes.push_back(b);
  const DepthCamera camera(scene, DepthCameraOptions{});
  // The chair looks at the leaf's +y face from its side of the wall.
  const nav::Pose2 pose(1.2, 1.5, std::atan2(-1.95, 1.35));
  const SimCameraFrame f = RenderAt(camera, pose);

  const Eigen::Vector3d face_point(2.55, -0.45, 1.0);
  const Projection pr = Project(camera, pose, face_point);
  ASSERT_GE(pr.u, 0);
  ASSERT_LT(pr.u, 512);
  ASSERT_GE(pr.v, 0);
  ASSERT_LT(pr.v, 424);
  const std::size_t c = PixelIndex(f, pr.u, pr.v);
  EXPECT_EQ(f.labels[c], HitClass::kDoorLeaf);
  EXPECT_NEAR(f.true_depth_m[c], pr.z, 0.01);
  EXPECT_NEAR(f.frame.depth_mm[c] / 1000.0, pr.z, 0.05);

  int leaf = 0;
  for (int v = 0; v < 424; ++v) {
    for (int u = 0; u < 512; ++u) {
      const std::size_t i = PixelIndex(f, u, v);
      if (f.labels[i] != HitClass::kDoorLeaf) continue;
      ++leaf;
      const Eigen::Vector3d p = BackProject(camera, pose, u, v, f.true_depth_m[i]);
      ASSERT_GE(p.x(), 2.1 - 1e-4);
      ASSERT_LE(p.x(), 3.0 + 1e-4);
      ASSERT_GE(p.y(), -0.49 - 1e-4);
      ASSERT_LE(p.y(), -0.45 + 1e-4);
      ASSERT_GE(p.z(), 0.01 - 1e-4);
      ASSERT_LE(p.z(), 2.03 + 1e-4);
    }
  }
  EXPECT_GT(leaf, 2000);
}

TEST(DepthCameraTest, GlassIsSeenThrough) {
  Scene scene;
  SolidBox pane = BoxSolid({1.8 + 0.005, 0}, {0.01, 20}, 0, 6, 0, Material::kGlass);
  scene.boxes.push_back(pane);                // face at optical depth 1.5
  scene.boxes.push_back(FacingWall(3.3, 1));  // 3.0 m behind it
  const DepthCamera camera(scene, LevelCamera(false, false, true));
  const SimCameraFrame f = RenderAt(camera, kOrigin);
  int wall = 0, glass = 0, other = 0, total = 0;
  for (int v = 112; v < 312; ++v) {
    for (int u = 156; u < 356; ++u) {
      const std::size_t i = PixelIndex(f, u, v);
      ASSERT_EQ(f.labels[i], HitClass::kBox);  // the truth: the pane is what the ray meets
      ++total;
      const int mm = f.frame.depth_mm[i];
      if (mm == 3000) {
        ++wall;
      } else if (mm == 1500) {
        ++glass;
      } else {
        ++other;
      }
    }
  }
  EXPECT_EQ(other, 0);
  EXPECT_NEAR(static_cast<double>(wall) / total, 0.95, 0.01);
  EXPECT_NEAR(static_cast<double>(glass) / total, 0.05, 0.01);

  // Colour: the wall shows through, darker and tinted, not the glass's own colour.
  DepthCameraOptions no_glass_options = LevelCamera(false, false, true);
  Scene bare;
  bare.boxes.push_back(FacingWall(3.3, 1));
  const SimCameraFrame g = RenderAt(DepthCamera(bare, no_glass_options), kOrigin);
  // Off the pane's highlight, which faces the camera at the image centre.
  const std::size_t c = PixelIndex(f, 180, 150);
  for (int ch = 0; ch < 3; ++ch) {
    EXPECT_LT(f.frame.rgb[3 * c + ch], g.frame.rgb[3 * c + ch] + 30);
    EXPECT_GT(f.frame.rgb[3 * c + ch], g.frame.rgb[3 * c + ch] / 2);
  }
  // The wall's texture is visible through the pane: the colour varies over it.
  std::set<std::tuple<int, int, int>> colors;
  for (int u = 156; u < 356; ++u) {
    const std::size_t i = PixelIndex(f, u, 212);
    colors.insert({f.frame.rgb[3 * i], f.frame.rgb[3 * i + 1], f.frame.rgb[3 * i + 2]});
  }
  EXPECT_GT(colors.size(), 5u);

  // Without material effects glass is an ordinary surface.
  const SimCameraFrame h = RenderAt(DepthCamera(scene, LevelCamera(false, false, false)), kOrigin);
  EXPECT_EQ(h.frame.depth_mm[c], 1500);
}

TEST(DepthCameraTest, TableTopIsSeenAboveTheFloorOnItsLegs) {
  Scene scene;
  scene.boxes.push_back(BoxSolid({2.0, 0}, {1.2, 0.8}, 0.70, 0.74, 0, Material::kWood));
  const Eigen::Vector2d legs[4] = {{1.43, -0.37}, {1.43, 0.37}, {2.57, -0.37}, {2.57, 0.37}};
  for (int i = 0; i < 4; ++i) {
    scene.cylinders.push_back(CylinderSolid(legs[i], 0.03, 0.0, 0.70, 1 + i, Material::kMetal));
  }
  const DepthCamera camera(scene, DepthCameraOptions{});
  const SimCameraFrame f = RenderAt(camera, kOrigin);
  int top = 0, leg = 0, floor_under = 0, top_face = 0;
  for (int v = 0; v < 424; ++v) {
    for (int u = 0; u < 512; ++u) {
      const std::size_t i = PixelIndex(f, u, v);
      if (f.labels[i] == HitClass::kNothing) continue;
      const Eigen::Vector3d p = BackProject(camera, kOrigin, u, v, f.true_depth_m[i]);
      switch (f.labels[i]) {
        case HitClass::kBox:
          ++top;
          ASSERT_GE(p.z(), 0.70 - 1e-4);
          ASSERT_LE(p.z(), 0.74 + 1e-4);
          ASSERT_LE(std::abs(p.x() - 2.0), 0.6 + 1e-4);
          ASSERT_LE(std::abs(p.y()), 0.4 + 1e-4);
          top_face += std::abs(p.z() - 0.74) < 1e-4;
          break;
        case HitClass::kCylinder: {
          ++leg;
          ASSERT_GE(p.z(), -1e-4);
          ASSERT_LE(p.z(), 0.70 + 1e-4);
          double nearest = 1e9;
          for (const Eigen::Vector2d& l : legs)
            nearest = std::min(nearest, (p.head<2>() - l).norm());
          ASSERT_LE(nearest, 0.03 + 1e-4);
          break;
        }
        case HitClass::kFloor:
          ASSERT_NEAR(p.z(), 0.0, 1e-6);
          floor_under += std::abs(p.x() - 2.0) < 0.5 && std::abs(p.y()) < 0.3;
          break;
        default:
          FAIL() << "unexpected label " << static_cast<int>(f.labels[i]);
      }
    }
  }
  EXPECT_GT(top, 5000);
  EXPECT_GT(top_face, top / 2);  // seen from above, mostly its top face
  EXPECT_GT(leg, 100);
  EXPECT_GT(floor_under, 100);  // the floor under the table shows between the legs
}

TEST(DepthCameraTest, FloorHoleIsSeenAsALowerFloorWithASide) {
  Scene scene;
  scene.holes.push_back({{{1.5, -0.5}, {2.5, -0.5}, {2.5, 0.5}, {1.5, 0.5}}, 0.18});
  const DepthCamera camera(scene, DepthCameraOptions{});
  const SimCameraFrame f = RenderAt(camera, kOrigin);
  int lower = 0, side = 0;
  for (int v = 0; v < 424; ++v) {
    for (int u = 0; u < 512; ++u) {
      const std::size_t i = PixelIndex(f, u, v);
      if (f.labels[i] == HitClass::kNothing) continue;
      const Eigen::Vector3d p = BackProject(camera, kOrigin, u, v, f.true_depth_m[i]);
      const bool inside = p.x() > 1.5 && p.x() < 2.5 && std::abs(p.y()) < 0.5;
      if (f.labels[i] == HitClass::kFloor) {
        if (inside) {
          ++lower;
          ASSERT_NEAR(p.z(), -0.18, 1e-5);
        } else {
          ASSERT_NEAR(p.z(), 0.0, 1e-5);
        }
      } else {
        ASSERT_EQ(f.labels[i], HitClass::kHoleSide);
        // Seen from inside the hole: the far side (x = 2.5) faces the camera, the lateral
        // sides (y = +-0.5) are seen at a slant, the near side (x = 1.5) never.
        const bool far_side = std::abs(p.x() - 2.5) < 1e-5;
        const bool lateral = std::abs(std::abs(p.y()) - 0.5) < 1e-5;
        ASSERT_TRUE(far_side || lateral) << p.transpose();
        side += far_side;
        ASSERT_GE(p.z(), -0.18 - 1e-5);
        ASSERT_LE(p.z(), 1e-5);
      }
    }
  }
  EXPECT_GT(lower, 3000);
  EXPECT_GT(side, 200);

  // Noisy depths of the lower floor still back-project near z = -0.18.
  const Projection pr = Project(camera, kOrigin, {2.0, 0.0, -0.18});
  const std::size_t c = PixelIndex(f, pr.u, pr.v);
  ASSERT_GT(f.frame.depth_mm[c], 0);
  EXPECT_NEAR(BackProject(camera, kOrigin, pr.u, pr.v, f.frame.depth_mm[c] / 1000.0).z(), -0.18,
              0.03);
}

TEST(DepthCameraTest, PersonCrossingIsSeenWhereItWalks) {
  Scene scene;
  scene.boxes.push_back(FacingWall(5.0, 0));
  const DepthCamera camera(scene, DepthCameraOptions{});
  auto person_at = [](double y) {
    return std::vector<SolidCylinder>{
        CylinderSolid({2.5, y}, 0.25, 0, 1.75, 100, Material::kFabric, HitClass::kPerson)};
  };
  // Mean lateral position of the person's pixels (world y), and how many there are.
  auto seen = [&](const SimCameraFrame& f, double* mean_y) {
    int count = 0;
    double sum = 0;
    for (int v = 0; v < 424; ++v) {
      for (int u = 0; u < 512; ++u) {
        const std::size_t i = PixelIndex(f, u, v);
        if (f.labels[i] != HitClass::kPerson) continue;
        ++count;
        sum += BackProject(camera, kOrigin, u, v, f.true_depth_m[i]).y();
      }
    }
    *mean_y = count > 0 ? sum / count : 0;
    return count;
  };
  double y = 0;
  EXPECT_EQ(seen(RenderAt(camera, kOrigin, {}, kSeed, 0), &y), 0);
  EXPECT_GT(seen(RenderAt(camera, kOrigin, person_at(-0.7), kSeed, 1), &y), 3000);
  EXPECT_NEAR(y, -0.7, 0.25);
  EXPECT_GT(seen(RenderAt(camera, kOrigin, person_at(0.7), kSeed, 2), &y), 3000);
  EXPECT_NEAR(y, 0.7, 0.25);
  // Far to the side, out of the 70 degree field of view.
  EXPECT_EQ(seen(RenderAt(camera, kOrigin, person_at(4.0), kSeed, 3), &y), 0);
  // The person hides the wall behind: those pixels return the person's depth (about 2.0 m).
  const SimCameraFrame f = RenderAt(camera, kOrigin, person_at(0.0), kSeed, 4);
  const Projection pr = Project(camera, kOrigin, {2.25, 0.0, 1.2});
  EXPECT_EQ(f.labels[PixelIndex(f, pr.u, pr.v)], HitClass::kPerson);
  EXPECT_NEAR(f.true_depth_m[PixelIndex(f, pr.u, pr.v)], pr.z, 5e-3);
}

TEST(DepthCameraTest, SameSeedSameBytesOtherSeedOtherNoise) {
  const Scene scene = testing::OfficeScene();
  const DepthCamera camera(scene, DepthCameraOptions{});
  const nav::Pose2 pose(2.0, 7.0, 0.3);
  const auto person = std::vector<SolidCylinder>{
      CylinderSolid({4.0, 7.2}, 0.25, 0, 1.75, 500, Material::kFabric, HitClass::kPerson)};
  const SimCameraFrame a = RenderAt(camera, pose, person, 7, 3);
  const SimCameraFrame b = RenderAt(DepthCamera(scene, DepthCameraOptions{}), pose, person, 7, 3);
  EXPECT_EQ(a.frame.depth_mm, b.frame.depth_mm);
  EXPECT_EQ(a.frame.rgb, b.frame.rgb);
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_EQ(a.true_depth_m, b.true_depth_m);

  const SimCameraFrame other_seed = RenderAt(camera, pose, person, 8, 3);
  const SimCameraFrame other_frame = RenderAt(camera, pose, person, 7, 4);
  auto differing = [](const SimCameraFrame& x, const SimCameraFrame& y) {
    int n = 0;
    for (std::size_t i = 0; i < x.frame.depth_mm.size(); ++i) {
      n += x.frame.depth_mm[i] != y.frame.depth_mm[i];
    }
    return n;
  };
  EXPECT_GT(differing(a, other_seed), 50000);
  EXPECT_GT(differing(a, other_frame), 50000);
  // Only the noise changes: the truth and the colour do not depend on the seed.
  EXPECT_EQ(a.labels, other_seed.labels);
  EXPECT_EQ(a.true_depth_m, other_seed.true_depth_m);
}

TEST(DepthCameraTest, MetalDropsOutAndReturnsTooFar) {
  Scene scene;
  scene.boxes.push_back(FacingWall(2.3, 0, Material::kMetal));
  const DepthCamera camera(scene, LevelCamera(true, false, true));
  int total = 0, dropped = 0, far = 0, normal = 0;
  for (std::uint64_t seq = 0; seq < 3; ++seq) {
    const SimCameraFrame f = RenderAt(camera, kOrigin, {}, kSeed, seq);
    for (int v = 112; v < 312; ++v) {
      for (int u = 156; u < 356; ++u) {
        const std::size_t i = PixelIndex(f, u, v);
        ++total;
        const double z = f.frame.depth_mm[i] / 1000.0;
        if (z == 0) {
          ++dropped;
        } else if (z > 2.05) {
          ++far;
          // 0.1..1.0 m farther along the ray: at least 0.093 m in z in this window.
          EXPECT_LE(z, 2.0 + 1.0 + 0.1);
        } else {
          ++normal;
          EXPECT_NEAR(z, 2.0, 0.035);
        }
      }
    }
  }
  EXPECT_NEAR(static_cast<double>(dropped) / total, 0.30, 0.01);
  EXPECT_NEAR(static_cast<double>(far) / total, 0.05, 0.005);
  EXPECT_NEAR(static_cast<double>(normal) / total, 0.65, 0.01);
}

TEST(DepthCameraTest, BlackDropoutRisesWithDistance) {
  const DepthCameraOptions options = LevelCamera(true, false, true);
  auto dropout = [&](double z) {
    Scene scene;
    scene.boxes.push_back(FacingWall(0.3 + z, 0, Material::kBlack));
    const DepthCamera camera(scene, options);
    int dropped = 0, total = 0;
    for (std::uint64_t seq = 0; seq < 4; ++seq) {
      const SimCameraFrame f = RenderAt(camera, kOrigin, {}, kSeed, seq);
      for (int v = 182; v < 242; ++v) {  // near the centre, where range ~ depth
        for (int u = 226; u < 286; ++u) {
          ++total;
          dropped += f.frame.depth_mm[PixelIndex(f, u, v)] == 0;
        }
      }
    }
    return static_cast<double>(dropped) / total;
  };
  EXPECT_LT(dropout(0.8), 0.001);
  EXPECT_NEAR(dropout(1.75), 0.20, 0.02);
  EXPECT_NEAR(dropout(2.5), 0.40, 0.02);
  EXPECT_NEAR(dropout(3.25), 0.60, 0.02);
  EXPECT_NEAR(dropout(4.2), 0.80, 0.02);
  // Paint does not drop out at any distance.
  Scene scene;
  scene.boxes.push_back(FacingWall(0.3 + 4.2, 0));
  const WindowStats s = CentreStats(RenderAt(DepthCamera(scene, options), kOrigin), 30);
  EXPECT_EQ(s.valid, s.total);
}

TEST(DepthCameraTest, FlyingPixelsLieBetweenForegroundAndBackground) {
  // A post 1.7 m ahead in front of a wall at 3.0 m: its silhouette pixels mix the two.
  Scene scene;
  scene.boxes.push_back(FacingWall(3.3, 0));
  scene.cylinders.push_back(CylinderSolid({2.0, 0}, 0.15, 0, 2.4, 1));
  DepthCameraOptions options = LevelCamera(false, true, false);
  const SimCameraFrame f = RenderAt(DepthCamera(scene, options), kOrigin);
  options.flying_pixels = false;
  const SimCameraFrame clean = RenderAt(DepthCamera(scene, options), kOrigin);
  int mixed = 0, edge = 0;
  for (int v = 100; v < 300; ++v) {
    for (int u = 1; u < 511; ++u) {
      const std::size_t i = PixelIndex(f, u, v);
      const int l = clean.frame.depth_mm[i - 1];
      const int r = clean.frame.depth_mm[i + 1];
      const int c = clean.frame.depth_mm[i];
      const bool at_edge = std::abs(l - c) > 150 || std::abs(r - c) > 150;
      if (!at_edge) {
        ASSERT_EQ(f.frame.depth_mm[i], c);  // away from edges nothing changes
        continue;
      }
      ++edge;
      if (f.frame.depth_mm[i] != c) {
        ++mixed;
        // Between the post (about 1.55..1.7 m) and the wall (3.0 m).
        EXPECT_GT(f.frame.depth_mm[i], 1500);
        EXPECT_LT(f.frame.depth_mm[i], 3000);
      }
    }
  }
  EXPECT_GT(edge, 600);  // both sides of both silhouette edges, 200 rows
  EXPECT_NEAR(static_cast<double>(mixed) / edge, 0.5, 0.07);
}

TEST(DepthCameraTest, ColourIsTexturedForPaintAndFlatForPlain) {
  auto colours = [](Material m, int* distinct, bool* constant) {
    Scene scene;
    scene.boxes.push_back(FacingWall(2.3, 3, m));
    const SimCameraFrame f = RenderAt(DepthCamera(scene, LevelCamera()), kOrigin);
    std::set<std::tuple<int, int, int>> set;
    for (int v = 50; v < 200; ++v) {  // upper half: only the wall
      for (int u = 0; u < 512; ++u) {
        const std::size_t i = PixelIndex(f, u, v);
        set.insert({f.frame.rgb[3 * i], f.frame.rgb[3 * i + 1], f.frame.rgb[3 * i + 2]});
      }
    }
    *distinct = static_cast<int>(set.size());
    *constant = set.size() == 1;
  };
  int n = 0;
  bool constant = false;
  colours(Material::kPaint, &n, &constant);
  EXPECT_GT(n, 20);
  colours(Material::kWood, &n, &constant);
  EXPECT_GT(n, 20);
  colours(Material::kFabric, &n, &constant);
  EXPECT_GT(n, 20);
  colours(Material::kPlain, &n, &constant);
  EXPECT_TRUE(constant);
}

TEST(DepthCameraTest, BlackIsDarkAndMetalHasAHighlight) {
  auto centre_and_corner = [](Material m) {
    Scene scene;
    scene.boxes.push_back(FacingWall(2.3, 3, m));
    const SimCameraFrame f = RenderAt(DepthCamera(scene, LevelCamera()), kOrigin);
    const std::size_t c = PixelIndex(f, 256, 212);
    const std::size_t e = PixelIndex(f, 20, 20);
    auto lum = [&](std::size_t i) {
      return (f.frame.rgb[3 * i] + f.frame.rgb[3 * i + 1] + f.frame.rgb[3 * i + 2]) / 3.0;
    };
    return std::pair<double, double>(lum(c), lum(e));
  };
  const auto black = centre_and_corner(Material::kBlack);
  EXPECT_LT(black.first, 40);
  EXPECT_LT(black.second, 40);
  const auto metal = centre_and_corner(Material::kMetal);
  EXPECT_GT(metal.first, metal.second + 60);  // the highlight faces the camera
}

TEST(DepthCameraTest, ColourIsRegisteredWithDepth) {
  // A plain box in front of a plain wall: the colour changes exactly where the label does.
  // Pick a box surface id whose flat colour differs from the wall's.
  int box_id = 1;
  const Color wall_albedo = Albedo(Material::kPlain, 0, 0, Eigen::Vector2d::Zero());
  while (Albedo(Material::kPlain, box_id, 0, Eigen::Vector2d::Zero()).r == wall_albedo.r) ++box_id;
  Scene scene;
  scene.boxes.push_back(FacingWall(3.3, 0, Material::kPlain));
  scene.boxes.push_back(BoxSolid({2.0, 0.0}, {0.4, 0.6}, 0.8, 1.6, box_id, Material::kPlain));
  const SimCameraFrame f = RenderAt(DepthCamera(scene, LevelCamera()), kOrigin);
  std::set<std::tuple<int, int, int>> box_colours, wall_colours;
  for (int v = 0; v < 200; ++v) {
    for (int u = 0; u < 512; ++u) {
      const std::size_t i = PixelIndex(f, u, v);
      const std::tuple<int, int, int> c{f.frame.rgb[3 * i], f.frame.rgb[3 * i + 1],
                                        f.frame.rgb[3 * i + 2]};
      if (f.labels[i] == HitClass::kWall) wall_colours.insert(c);
      if (f.labels[i] == HitClass::kBox) box_colours.insert(c);
    }
  }
  ASSERT_EQ(wall_colours.size(), 1u);
  ASSERT_GE(box_colours.size(), 1u);  // its front, and maybe its top or bottom face
  EXPECT_EQ(box_colours.count(*wall_colours.begin()), 0u);
}

// Both first-hit searches: Render must agree with CastRay whichever it uses.
class RendererTest : public ::testing::TestWithParam<const char*> {
 protected:
  DepthCameraOptions Options(DepthCameraOptions o = {}) const {
    o.renderer = GetParam();
    return o;
  }
};

TEST_P(RendererTest, RenderAgreesWithCastRayEverywhere) {
  // The per-frame screen binning (or the scanline spans) and the grid walk of CastRay are two
  // indexes over the same geometry: every pixel's truth must match the ray cast through it.
  const Scene scene = testing::OfficeScene();
  const DepthCameraOptions options = Options();
  const DepthCamera camera(scene, options);
  const std::vector<SolidCylinder> person{
      CylinderSolid({6.0, 7.1}, 0.25, 0, 1.75, 900, Material::kFabric, HitClass::kPerson)};
  const nav::Pose2 poses[] = {
      {2.0, 7.0, 0.0}, {10.0, 7.2, 3.0}, {2.0, 2.0, 0.8}, {17.0, 7.0, 0.1}, {6.5, 10.0, -1.2}};
  const nav::CameraIntrinsics& k = options.intrinsics;
  int compared = 0;
  for (const nav::Pose2& pose : poses) {
    const SimCameraFrame f = RenderAt(camera, pose, person);
    const Eigen::Isometry3d world_T_camera = camera.WorldTCamera(pose);
    for (int v = 0; v < 424; v += 5) {
      for (int u = 0; u < 512; u += 5) {
        const Eigen::Vector3d d_cam((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
        const Eigen::Vector3d d = world_T_camera.linear() * d_cam;
        const std::optional<RayHit> hit =
            camera.CastRay(world_T_camera.translation(), d, k.max_range * d_cam.norm(), person);
        const std::size_t i = PixelIndex(f, u, v);
        ++compared;
        if (!hit) {
          ASSERT_EQ(f.labels[i], HitClass::kNothing) << u << "," << v;
          continue;
        }
        ASSERT_EQ(f.labels[i], hit->hit_class) << u << "," << v;
        ASSERT_NEAR(f.true_depth_m[i] * d_cam.norm(), hit->distance, 1e-4) << u << "," << v;
      }
    }
  }
  EXPECT_GT(compared, 40000);
}

INSTANTIATE_TEST_SUITE_P(BothRenderers, RendererTest, ::testing::Values("raster", "raycast"));

void ExpectSameFrame(const SimCameraFrame& a, const SimCameraFrame& b) {
  ASSERT_EQ(a.labels.size(), b.labels.size());
  EXPECT_TRUE(a.labels == b.labels);
  EXPECT_TRUE(a.true_depth_m == b.true_depth_m);
  EXPECT_TRUE(a.frame.depth_mm == b.frame.depth_mm);
  EXPECT_TRUE(a.frame.rgb == b.frame.rgb);
}

TEST(DepthCameraTest, RasterAndRaycastRenderTheSameBytes) {
  // The scanline path runs the ray caster's exact test in its order over a superset of the
  // pixels each candidate can cover, so every output must be the same to the bit.
  const Scene office = testing::OfficeScene();
  DepthCameraOptions raster_options;
  raster_options.renderer = "raster";
  DepthCameraOptions raycast_options;
  raycast_options.renderer = "raycast";
  const std::vector<SolidCylinder> people{
      CylinderSolid({6.0, 7.1}, 0.25, 0, 1.75, 900, Material::kFabric, HitClass::kPerson),
      CylinderSolid({2.4, 7.0}, 0.25, 0, 1.75, 901, Material::kFabric, HitClass::kPerson)};
  {
    const DepthCamera raster(office, raster_options);
    const DepthCamera raycast(office, raycast_options);
    // Along the corridor, into rooms, through the glass divider, over the hole, and inside a
    // person (a camera inside a solid does not see it).
    const nav::Pose2 poses[] = {{2.0, 7.0, 0.0},  {10.0, 7.2, 3.0},  {2.0, 2.0, 0.8},
                                {17.0, 7.0, 0.1}, {6.5, 10.0, -1.2}, {7.0, 3.0, 3.14},
                                {16.5, 7.0, 0.0}, {2.1, 7.0, 0.3},   {0.3, 0.3, 0.785}};
    for (std::size_t i = 0; i < std::size(poses); ++i) {
      SCOPED_TRACE(i);
      ExpectSameFrame(RenderAt(raster, poses[i], people, 5, i),
                      RenderAt(raycast, poses[i], people, 5, i));
    }
  }
  // A wall close enough to cross the near plane's clipping, rotated boxes, and no colour.
  Scene near;
  near.boxes.push_back(BoxSolid({0.2, 0.0}, {0.3, 0.3}, 0.5, 1.5, 0, Material::kWood, 0.4));
  near.boxes.push_back(FacingWall(3.0, 1));
  near.boxes.push_back(BoxSolid({0.3, 0.5}, {0.4, 0.2}, 0.0, 2.0, 3, Material::kBlack));
  near.boxes.push_back(BoxSolid({1.5, 0.8}, {0.4, 0.4}, 0, 1.0, 2, Material::kMetal, 0.7));
  near.holes.push_back({{{1.0, -0.5}, {2.0, -0.3}, {1.8, 0.5}}, 0.3});
  for (const bool rgb : {true, false}) {
    raster_options.render_rgb = rgb;
    raycast_options.render_rgb = rgb;
    for (const double yaw : {0.0, 0.3, -0.5}) {
      ExpectSameFrame(RenderAt(DepthCamera(near, raster_options), {0.0, 0.0, yaw}, people),
                      RenderAt(DepthCamera(near, raycast_options), {0.0, 0.0, yaw}, people));
    }
  }
}

TEST(DepthCameraTest, OptionsValidate) {
  DepthCameraOptions o;
  EXPECT_TRUE(o.Validate().ok());
  o.rgb_max_depth_m = 3.0;
  EXPECT_FALSE(o.Validate().ok());
  o = DepthCameraOptions{};
  o.intrinsics.min_range = 5.0;
  EXPECT_FALSE(o.Validate().ok());
  o = DepthCameraOptions{};
  o.renderer = "raytrace";
  EXPECT_FALSE(o.Validate().ok());
}

}  // namespace
}  // namespace autochair::hw::sim
