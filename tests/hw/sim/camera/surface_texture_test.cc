#include "hw/sim/camera/surface_texture.h"

#include <gtest/gtest.h>

#include <set>
#include <tuple>

namespace autochair::hw::sim {
namespace {

std::tuple<float, float, float> Key(const Color& c) { return {c.r, c.g, c.b}; }

// Distinct albedos over a 1 m square sampled every 1 cm.
int DistinctAlbedos(Material m, int surface_id) {
  std::set<std::tuple<float, float, float>> set;
  for (int i = 0; i < 100; ++i) {
    for (int j = 0; j < 100; ++j) {
      set.insert(Key(Albedo(m, surface_id, 0, Eigen::Vector2d(0.01 * i, 0.01 * j))));
    }
  }
  return static_cast<int>(set.size());
}

TEST(SurfaceTextureTest, TexturedMaterialsVaryPlainDoesNot) {
  EXPECT_GT(DistinctAlbedos(Material::kPaint, 3), 50);
  EXPECT_GT(DistinctAlbedos(Material::kWood, 3), 50);
  EXPECT_GT(DistinctAlbedos(Material::kFabric, 3), 50);
  EXPECT_GT(DistinctAlbedos(Material::kMetal, 3), 50);
  EXPECT_GT(DistinctAlbedos(Material::kBlack, 3), 5);
  EXPECT_EQ(DistinctAlbedos(Material::kPlain, 3), 1);
}

TEST(SurfaceTextureTest, TexturesAreDeterministicAndDifferPerSurface) {
  const Eigen::Vector2d uv(0.37, 1.21);
  EXPECT_EQ(Key(Albedo(Material::kPaint, 5, 1, uv)), Key(Albedo(Material::kPaint, 5, 1, uv)));
  int differ = 0;
  for (int id = 0; id < 20; ++id) {
    differ +=
        Key(Albedo(Material::kWood, id, 0, uv)) != Key(Albedo(Material::kWood, id + 1, 0, uv));
  }
  EXPECT_GT(differ, 15);
  // Negative coordinates (the floor's) are textured as well.
  EXPECT_NE(Key(Albedo(Material::kPaint, -1, 0, {-3.3, -2.2})),
            Key(Albedo(Material::kPaint, -1, 0, {-3.9, -2.2})));
}

TEST(SurfaceTextureTest, ShadingDependsOnTheFaceAndMetalShines) {
  SurfacePoint s;
  s.material = Material::kPlain;
  s.normal = Eigen::Vector3d::UnitX();
  const Color px = ShadeOpaque(s, -Eigen::Vector3d::UnitX());
  s.normal = Eigen::Vector3d::UnitY();
  const Color py = ShadeOpaque(s, -Eigen::Vector3d::UnitY());
  s.normal = Eigen::Vector3d::UnitZ();
  const Color pz = ShadeOpaque(s, -Eigen::Vector3d::UnitZ());
  EXPECT_NE(px.r, py.r);
  EXPECT_GT(pz.r, px.r);
  s.material = Material::kMetal;
  s.normal = -Eigen::Vector3d::UnitX();
  const Color facing = ShadeOpaque(s, Eigen::Vector3d::UnitX());
  const Color oblique = ShadeOpaque(s, Eigen::Vector3d(1, 1, 0).normalized());
  EXPECT_GT(facing.r, oblique.r + 100);
}

}  // namespace
}  // namespace autochair::hw::sim
