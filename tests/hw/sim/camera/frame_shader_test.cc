#include "hw/sim/camera/frame_shader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tests/hw/sim/camera/camera_test_scenes.h"

namespace autochair::hw::sim {
namespace {

// The per-frame fast path must give the colours of the general path (Describe + ShadeOpaque)
// for every kind of surface: box faces of all orientations, cylinder caps and sides, the floor,
// a dynamic person.
TEST(FrameShaderTest, MatchesTheGeneralShading) {
  Scene scene = testing::OfficeScene();
  const RayCaster caster(scene);
  std::vector<Primitive> dynamic{Primitive::FromCylinder(testing::CylinderSolid(
      {6.0, 7.1}, 0.25, 0, 1.75, 900, Material::kFabric, HitClass::kPerson))};
  dynamic[0].index = static_cast<int>(caster.primitives().size());
  FrameShader shader(caster, dynamic);
  TextureCache cache;

  std::mt19937 rng(3);
  std::uniform_real_distribution<double> x(0.5, 19.5), y(0.5, 13.5), h(0.3, 2.0), dir(-1, 1);
  int compared = 0, differ = 0;
  for (int n = 0; n < 20000; ++n) {
    const Eigen::Vector3d o(x(rng), y(rng), h(rng));
    const Eigen::Vector3d d(dir(rng), dir(rng), dir(rng));
    const RawHit hit = caster.Cast(o, d, 0, 30, dynamic);
    if (!hit.valid) continue;
    ++compared;
    const Color fast = shader.Shade(hit, o, d);
    const Color general = ShadeOpaque(caster.Describe(hit, o, d), d, cache);
    const float e = std::max(
        {std::abs(fast.r - general.r), std::abs(fast.g - general.g), std::abs(fast.b - general.b)});
    // Equal up to float rounding, except where rounding moves a point across a texture cell.
    if (e > 0.01f) ++differ;
  }
  EXPECT_GT(compared, 15000);
  EXPECT_LE(differ, compared / 1000);
}

}  // namespace
}  // namespace autochair::hw::sim
