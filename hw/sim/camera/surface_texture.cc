#include "hw/sim/camera/surface_texture.h"

#include "hw/sim/camera/pixel_random.h"

namespace autochair::hw::sim {
namespace {

struct Palette {
  const Color* colors;
  int size;
};

constexpr Color kPaintColors[] = {{226, 221, 206}, {201, 211, 222}, {231, 214, 188},
                                  {192, 207, 186}, {216, 192, 190}, {238, 238, 232}};
constexpr Color kWoodColors[] = {{152, 106, 66}, {176, 126, 82}, {122, 82, 52}, {191, 151, 101}};
constexpr Color kFabricColors[] = {
    {62, 92, 152}, {152, 52, 52}, {72, 122, 72}, {122, 112, 102}, {172, 142, 62}};
constexpr Color kMetalColors[] = {{172, 174, 177}, {151, 151, 156}, {191, 186, 176}};
constexpr Color kGlassColors[] = {{182, 222, 226}};
constexpr Color kBlackColors[] = {{26, 26, 29}, {30, 28, 27}};
constexpr Color kPlainColors[] = {{201, 201, 201}, {181, 191, 201}, {211, 201, 181}};

Palette PaletteOf(Material m) {
  switch (m) {
    case Material::kPaint:
      return {kPaintColors, 6};
    case Material::kWood:
      return {kWoodColors, 4};
    case Material::kFabric:
      return {kFabricColors, 5};
    case Material::kMetal:
      return {kMetalColors, 3};
    case Material::kGlass:
      return {kGlassColors, 1};
    case Material::kBlack:
      return {kBlackColors, 2};
    case Material::kPlain:
      return {kPlainColors, 3};
  }
  return {kPaintColors, 6};
}

// A 32-bit key per (surface, material, face, pattern layer), mixed so that neighbouring ids
// differ.
std::uint32_t LayerKey(std::uint64_t face_key, std::uint32_t layer) {
  return static_cast<std::uint32_t>(Mix64(face_key + 0x9e3779b97f4a7c15ULL * (layer + 1)));
}

}  // namespace

SurfaceTexture MakeSurfaceTexture(Material material, int surface_id, int face) {
  SurfaceTexture t;
  t.material = material;
  t.surface_id = surface_id;
  t.face = face;
  const std::uint64_t key =
      Mix64((static_cast<std::uint64_t>(static_cast<std::uint32_t>(surface_id)) << 8) |
            static_cast<std::uint64_t>(material));
  const Palette palette = PaletteOf(material);
  t.base = palette.colors[key % static_cast<std::uint64_t>(palette.size)];
  const std::uint64_t face_key = Mix64(key ^ (static_cast<std::uint64_t>(face) + 1));
  t.keys[0] = LayerKey(face_key, 0);
  t.keys[1] = LayerKey(face_key, 1);
  return t;
}

Color Albedo(const SurfaceTexture& t, const Eigen::Vector2d& uv) {
  return Scaled(t.base, PatternFactor(t, uv.x(), uv.y()));
}

Color Albedo(Material material, int surface_id, int face, const Eigen::Vector2d& uv) {
  return Albedo(MakeSurfaceTexture(material, surface_id, face), uv);
}

Color ShadeOpaque(const SurfacePoint& s, const Eigen::Vector3d& view, TextureCache& cache) {
  const SurfaceTexture& t = cache.Get(s.material, s.surface_id, s.face);
  Color c = Scaled(Scaled(t.base, FaceBrightness(s.normal)), PatternFactor(t, s.uv.x(), s.uv.y()));
  if (s.material == Material::kMetal) {
    const float h = MetalHighlight(s.normal, view);
    c = {c.r + h, c.g + h, c.b + h};
  }
  return c;
}

Color ShadeOpaque(const SurfacePoint& s, const Eigen::Vector3d& view) {
  TextureCache cache;
  return ShadeOpaque(s, view, cache);
}

Color ThroughGlass(const SurfacePoint& glass, const Eigen::Vector3d& view, const Color& behind,
                   TextureCache& cache) {
  const Color tint = Albedo(cache.Get(Material::kGlass, glass.surface_id, glass.face), glass.uv);
  const float h = GlassHighlight(glass.normal, view);
  constexpr float kPass = 0.55f / 255.f;  // transmitted fraction per unit of tint
  return {behind.r * (0.3f + kPass * tint.r) + 0.1f * tint.r + h,
          behind.g * (0.3f + kPass * tint.g) + 0.1f * tint.g + h,
          behind.b * (0.3f + kPass * tint.b) + 0.1f * tint.b + h};
}

Color ThroughGlass(const SurfacePoint& glass, const Eigen::Vector3d& view, const Color& behind) {
  TextureCache cache;
  return ThroughGlass(glass, view, behind, cache);
}

Color BackgroundColor() { return {96, 96, 104}; }

}  // namespace autochair::hw::sim
