// Frame bytes pinned down: the renderer is optimised often, and every optimisation must keep
// the frames it renders (depth, colour, labels, true depth) bit for bit. These tests hash whole
// frames: two runs agree, the two renderers agree, and the office scene of camera_test_scenes.h
// still renders the hashes recorded before the per-run renderer (a change that is meant to
// alter pixels re-records them and says why).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "hw/sim/bundled_worlds.h"
#include "hw/sim/camera/cpu_features.h"
#include "hw/sim/camera/depth_camera.h"
#include "hw/sim/camera/frame_shader.h"
#include "hw/sim/camera/surface_texture.h"
#include "hw/sim/scene.h"
#include "tests/hw/sim/camera/camera_test_scenes.h"

namespace autochair::hw::sim {
namespace {

// FNV-1a over bytes.
std::uint64_t Fnv(const void* data, std::size_t size, std::uint64_t h = 1469598103934665603ULL) {
  const auto* b = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    h ^= b[i];
    h *= 1099511628211ULL;
  }
  return h;
}

struct FrameHashes {
  std::uint64_t depth = 0, rgb = 0, labels = 0, true_depth = 0;
  friend bool operator==(const FrameHashes&, const FrameHashes&) = default;
};

FrameHashes HashOf(const SimCameraFrame& f) {
  return {Fnv(f.frame.depth_mm.data(), f.frame.depth_mm.size() * sizeof(std::uint16_t)),
          Fnv(f.frame.rgb.data(), f.frame.rgb.size()),
          Fnv(f.labels.data(), f.labels.size() * sizeof(HitClass)),
          Fnv(f.true_depth_m.data(), f.true_depth_m.size() * sizeof(float))};
}

std::string Hex(const FrameHashes& h) {
  char s[96];
  std::snprintf(s, sizeof s, "{0x%016llxULL, 0x%016llxULL, 0x%016llxULL, 0x%016llxULL}",
                static_cast<unsigned long long>(h.depth), static_cast<unsigned long long>(h.rgb),
                static_cast<unsigned long long>(h.labels),
                static_cast<unsigned long long>(h.true_depth));
  return s;
}

// Views of a world: its first starts (four at most), each turned three ways, with the people
// where they are at 3 s.
std::vector<FrameHashes> HashViews(const World& world, const DepthCameraOptions& options) {
  const Scene scene = BuildScene(world);
  const DepthCamera camera(scene, options);
  const std::vector<SolidCylinder> people = PeopleAt(world, 3.0);
  std::vector<FrameHashes> out;
  std::uint64_t sequence = 0;
  for (std::size_t k = 0; k < std::min<std::size_t>(world.starts.size(), 4); ++k) {
    const auto& start = world.starts[k];
    for (const double turn : {0.0, 2.1, -2.1}) {
      const nav::Pose2 pose(start.pose.x(), start.pose.y(), start.pose.yaw() + turn);
      out.push_back(
          HashOf(camera.Render(pose, people, nav::TimeFromSeconds(0.1 * sequence), 11, sequence)));
      ++sequence;
    }
  }
  return out;
}

class BundledWorldFrames : public ::testing::TestWithParam<const char*> {};

TEST_P(BundledWorldFrames, TwoRunsAndBothRenderersGiveTheSameBytes) {
  auto world = LoadBundledWorld(GetParam());
  ASSERT_TRUE(world.ok()) << world.status().message();
  ASSERT_FALSE(world->starts.empty());
  DepthCameraOptions raster;
  DepthCameraOptions raycast;
  raycast.renderer = "raycast";
  const std::vector<FrameHashes> a = HashViews(*world, raster);
  EXPECT_EQ(a, HashViews(*world, raster));
  EXPECT_EQ(a, HashViews(*world, raycast));
  // Without colour the depth and the truth are the same.
  DepthCameraOptions no_rgb;
  no_rgb.render_rgb = false;
  const std::vector<FrameHashes> d = HashViews(*world, no_rgb);
  ASSERT_EQ(d.size(), a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(d[i].depth, a[i].depth) << "view " << i;
    EXPECT_EQ(d[i].labels, a[i].labels) << "view " << i;
    EXPECT_EQ(d[i].true_depth, a[i].true_depth) << "view " << i;
  }
}

// The AVX2 and AVX-512 loops (chosen at run time) and the SSE2 ones give the same bytes, so a
// frame does not depend on the machine. On a CPU without them the runs take the lower paths.
TEST_P(BundledWorldFrames, BaselineAvx2AndAvx512PathsGiveTheSameBytes) {
  auto world = LoadBundledWorld(GetParam());
  ASSERT_TRUE(world.ok()) << world.status().message();
  const std::vector<FrameHashes> best = HashViews(*world, DepthCameraOptions{});
  CapSimdLevel(SimdLevel::kBaseline);
  const std::vector<FrameHashes> baseline = HashViews(*world, DepthCameraOptions{});
  CapSimdLevel(SimdLevel::kAvx2);
  const std::vector<FrameHashes> avx2 = HashViews(*world, DepthCameraOptions{});
  CapSimdLevel(SimdLevel::kAvx512);  // the CPU's best again
  EXPECT_EQ(best, baseline);
  EXPECT_EQ(avx2, baseline);
}

INSTANTIATE_TEST_SUITE_P(Worlds, BundledWorldFrames,
                         ::testing::Values("office", "apartment", "doors"));

// The office scene from three poses (the glass room, the metal cabinets and legs, the black
// shelf, the floor hole, two people): the hashes the per-pixel renderer gave before the per-run
// one replaced it. A different compiler or floating-point model may legitimately change them.
// The depth hashes were re-recorded when the axial noise moved to one 64-bit draw per pixel
// pair (NoiseNormal in pixel_random.h, half the hashing per depth pixel): the noise is drawn
// from the same distribution, only the stream differs. Colour, labels and true depth kept
// their bytes.
TEST(FrameHashTest, OfficeSceneRendersTheRecordedBytes) {
  const Scene scene = testing::OfficeScene();
  const DepthCamera camera(scene, DepthCameraOptions{});
  const std::vector<SolidCylinder> people{
      testing::CylinderSolid({6.0, 7.1}, 0.25, 0, 1.75, 900, Material::kFabric, HitClass::kPerson),
      testing::CylinderSolid({12.0, 6.8}, 0.25, 0, 1.75, 901, Material::kFabric,
                             HitClass::kPerson)};
  const nav::Pose2 poses[] = {{2.0, 7.0, 0.3}, {9.0, 7.0, 1.7}, {16.5, 7.2, -0.2}};
  const FrameHashes expected[] = {
      {0x7899ab25e65b3c13ULL, 0xe39e62c123cc1e37ULL, 0xcf9adabf669038b4ULL, 0xaef0d525e0ddd3f3ULL},
      {0x8856b30605822fc6ULL, 0x0083dac3a565a692ULL, 0x2e63491532307ca4ULL, 0xda2ca338dcf5e6bcULL},
      {0x3543db7c4d6a2cdeULL, 0xf61bd9ffb003d06eULL, 0x8000bb5aab14273cULL, 0x9d5776b15fca6591ULL},
  };
  for (int i = 0; i < 3; ++i) {
    const FrameHashes h =
        HashOf(camera.Render(poses[i], people, nav::TimeFromSeconds(0.1 * i), 5, i));
    EXPECT_EQ(h, expected[i]) << "pose " << i << " now renders " << Hex(h);
  }
}

// The per-run shading gives Shade's colours exactly, on every kind of surface a row crosses.
TEST(FrameHashTest, ShadeRunMatchesShadePixelByPixel) {
  const Scene scene = testing::OfficeScene();
  const RayCaster caster(scene);
  std::vector<Primitive> dynamic{Primitive::FromCylinder(testing::CylinderSolid(
      {6.0, 7.1}, 0.25, 0, 1.75, 900, Material::kFabric, HitClass::kPerson))};
  dynamic[0].index = static_cast<int>(caster.primitives().size());
  FrameShader run_shader(caster, dynamic);
  FrameShader pixel_shader(caster, dynamic);
  int pixels = 0;
  for (const nav::Pose2& pose : {nav::Pose2(2.0, 7.0, 0.3), nav::Pose2(9.0, 7.0, 1.7),
                                 nav::Pose2(16.5, 7.2, -0.2), nav::Pose2(5.0, 3.0, 2.5)}) {
    const Eigen::Vector3d o(pose.x(), pose.y(), 1.2);
    for (int row = 0; row < 40; ++row) {
      // One image-like row of rays: a sweep across 70 degrees, pitched down by row.
      const double pitch = -0.6 + 0.03 * row;
      std::vector<PixelRay> rays;
      std::vector<RawHit> hits;
      for (int u = 0; u < 400; ++u) {
        const double yaw = pose.yaw() + 0.6 - 1.2 * u / 399.0;
        const Eigen::Vector3d d(std::cos(yaw), std::sin(yaw), std::tan(pitch));
        const RawHit hit = caster.Cast(o, d, 0, 30, dynamic);
        if (!hit.valid) continue;
        rays.push_back(MakePixelRay(d));
        hits.push_back(hit);
      }
      // Runs of one surface, as the renderer cuts them.
      for (std::size_t a = 0; a < hits.size();) {
        std::size_t b = a + 1;
        while (b < hits.size() && hits[b].primitive == hits[a].primitive &&
               hits[b].face == hits[a].face && hits[b].part == hits[a].part &&
               hits[b].hole == hits[a].hole) {
          ++b;
        }
        std::vector<float> rgb(3 * (b - a));
        run_shader.ShadeRun(&hits[a], &rays[a], static_cast<int>(b - a), o, rgb.data());
        for (std::size_t i = a; i < b; ++i) {
          const Color c = pixel_shader.Shade(hits[i], o, rays[i].d);
          const float* r = &rgb[3 * (i - a)];
          ASSERT_TRUE(r[0] == c.r && r[1] == c.g && r[2] == c.b) << "pixel " << i << " row " << row;
          ++pixels;
        }
        a = b;
      }
    }
  }
  EXPECT_GT(pixels, 20000);
}

// The row conversion rounds and clamps as StoreRgb does, including out-of-range values.
TEST(FrameHashTest, StoreRgbRowMatchesStoreRgb) {
  std::vector<float> in;
  for (int i = 0; i < 300; ++i) in.push_back(-20.0f + 1.37f * static_cast<float>(i) + 0.5f);
  in.insert(in.end(), {0.5f, 1.5f, 2.5f, 254.5f, 255.5f, -0.5f, 1e9f, -1e9f,
                       std::numeric_limits<float>::quiet_NaN()});
  while (in.size() % 3 != 0) in.push_back(128.0f);
  const int n = static_cast<int>(in.size() / 3);
  std::vector<std::uint8_t> row(in.size()), pixel(in.size());
  StoreRgbRow(in.data(), n, row.data());
  for (int i = 0; i < n; ++i) StoreRgb({in[3 * i], in[3 * i + 1], in[3 * i + 2]}, &pixel[3 * i]);
  EXPECT_EQ(row, pixel);
}

}  // namespace
}  // namespace autochair::hw::sim
