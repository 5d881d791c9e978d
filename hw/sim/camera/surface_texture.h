#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "hw/sim/camera/ray_caster.h"
#include "hw/sim/world.h"

namespace autochair::hw::sim {

// The colour camera's appearance model: a deterministic procedural texture per surface (from
// its material, surface id and face) in surface coordinates, so that image features exist,
// sit still on the surface as the camera moves, and repeat between runs; and simple shading.
// Textures use blocky cell patterns (boards, blotches, weave) because their edges and corners
// are what feature detectors find. No image noise: identical inputs give identical colours.

struct Color {
  float r = 0, g = 0, b = 0;  // 0..255
};

inline Color Scaled(const Color& c, float k) { return {c.r * k, c.g * k, c.b * k}; }

// What a surface's texture is made of: its base colour and pattern keys. Deriving them costs
// more than evaluating the pattern, and neighbouring pixels mostly see the same surface, so
// renderers keep them (TextureCache, FrameShader).
struct SurfaceTexture {
  Material material = Material::kPaint;
  int surface_id = 0;
  int face = 0;
  Color base;
  std::uint32_t keys[2] = {0, 0};  // pattern layers

  // The coarse layer's newest cell and value: a coarse cell spans many pixels, so most
  // lookups repeat the previous one. A pure memo: results do not depend on it.
  struct Memo {
    int x = 0, y = 0;
    float value = 0;
    bool valid = false;
  };
  mutable Memo coarse;
};

SurfaceTexture MakeSurfaceTexture(Material material, int surface_id, int face);

namespace texture_detail {

// floor() for texture coordinates: a shifted truncation (no libm call, no int-to-double
// round trip, no branch) inside +-2^20 cells, which covers any building.
inline int FloorToInt(double x) {
  constexpr double kShift = 1048576.0;
  x = x < kShift - 1 ? x : kShift - 1;  // clamped (beyond +-1 km for the finest patterns)
  x = x > -kShift ? x : -kShift;
  return static_cast<int>(x + kShift) - static_cast<int>(kShift);
}

// A value in [0, 1) for cell (ix, iy) of a pattern layer: the coordinates spread by two odd
// multipliers, then two multiply-xorshift rounds; cheap, and enough to decorrelate cells.
inline float CellValue(std::uint32_t key, int ix, int iy) {
  std::uint32_t h = key ^ (static_cast<std::uint32_t>(ix) * 0x9e3779b1U) ^
                    (static_cast<std::uint32_t>(iy) * 0x85ebca77U);
  h ^= h >> 16;
  h *= 0x7feb352dU;
  h ^= h >> 15;
  h *= 0x846ca68bU;
  h ^= h >> 16;
  return static_cast<float>(h >> 8) * (1.0f / 16777216.0f);
}

// The coarse layer's value at cell (ix, iy), through the texture's memo.
inline float CoarseCell(const SurfaceTexture& t, int ix, int iy) {
  SurfaceTexture::Memo& m = t.coarse;
  if (!m.valid || m.x != ix || m.y != iy) m = {ix, iy, CellValue(t.keys[0], ix, iy), true};
  return m.value;
}

}  // namespace texture_detail

// The integer cell coordinates a pattern's value depends on at one point: equal cells, equal
// values, so a renderer may reuse the value while consecutive pixels stay in one cell.
struct PatternCell {
  int a = 0, b = 0, c = 0;
  friend bool operator==(const PatternCell&, const PatternCell&) = default;
};

namespace texture_detail {

// Material M's cell at surface coordinates (u, v), m, and its brightness factor there. Each
// pattern computes one fine cell index per axis and derives its coarse cells by a shift (a
// power-of-two multiple), so a pixel costs one floor per axis and mostly one hash.
template <Material M>
inline PatternCell CellAt(double u, double v) {
  if constexpr (M == Material::kPaint || M == Material::kFabric) {
    // Paint: a fine speckle (4 cm) over soft blotches of a roller (8 x 4 = 32 cm).
    // Fabric: a 1 cm weave over shading patches of 16 cm.
    constexpr double kScale = M == Material::kPaint ? 25.0 : 100.0;
    return {FloorToInt(u * kScale), FloorToInt(v * kScale), 0};
  } else if constexpr (M == Material::kWood) {
    // Boards 0.128 m wide and 1.024 m long (cells of 16 mm: 8 across, 64 along), staggered,
    // each with its own tone, and grain lines 4 mm apart along them.
    const int board_row = FloorToInt(v * 62.5) >> 3;
    const int along = FloorToInt(u * 62.5) + 23 * board_row;  // staggers the joints
    return {along >> 6, board_row, FloorToInt(v * 250.0)};
  } else if constexpr (M == Material::kMetal) {
    // Brushed lines along u (3 mm) over panels of about half a metre.
    return {FloorToInt(v * (1 / 0.003)), FloorToInt(u * 2.0), 0};
  } else if constexpr (M == Material::kBlack) {
    // Patches of 8 cm.
    return {FloorToInt(u * 12.5), FloorToInt(v * 12.5), 0};
  } else {
    return {};
  }
}

template <Material M>
inline float CellPattern(const SurfaceTexture& t, const PatternCell& cell) {
  if constexpr (M == Material::kPaint) {
    return 0.86f + 0.18f * CoarseCell(t, cell.a >> 3, cell.b >> 3) +
           0.08f * CellValue(t.keys[1], cell.a, cell.b);
  } else if constexpr (M == Material::kWood) {
    const float tone = 0.78f + 0.30f * CoarseCell(t, cell.a, cell.b);
    return tone * (0.90f + 0.14f * CellValue(t.keys[1], cell.a, cell.c));
  } else if constexpr (M == Material::kFabric) {
    static constexpr float kWeave[2] = {1.05f, 0.92f};  // looked up: no branch per pixel
    const float weave = kWeave[(cell.a + cell.b) & 1];
    return weave * (0.84f + 0.22f * CoarseCell(t, cell.a >> 4, cell.b >> 4));
  } else if constexpr (M == Material::kMetal) {
    return 0.88f + 0.10f * CellValue(t.keys[1], 0, cell.a) +
           0.10f * CoarseCell(t, cell.b, cell.a >> 7);
  } else if constexpr (M == Material::kBlack) {
    return 0.75f + 0.5f * CoarseCell(t, cell.a, cell.b);
  } else {
    return 1.0f;  // glass and plain: no features
  }
}

}  // namespace texture_detail

// Does material M have a pattern (glass and plain are one flat colour)?
template <Material M>
constexpr bool kHasPattern = M != Material::kGlass&& M != Material::kPlain;

// Material M's brightness factor at surface coordinates (u, v), m.
template <Material M>
inline float MaterialPattern(const SurfaceTexture& t, double u, double v) {
  return texture_detail::CellPattern<M>(t, texture_detail::CellAt<M>(u, v));
}

// Calls fn.template operator()<M>() with M = m: per-material code (a templated lambda) is
// chosen once, not per pixel.
template <class Fn>
inline decltype(auto) WithMaterial(Material m, Fn&& fn) {
  switch (m) {
    case Material::kWood:
      return fn.template operator()<Material::kWood>();
    case Material::kFabric:
      return fn.template operator()<Material::kFabric>();
    case Material::kMetal:
      return fn.template operator()<Material::kMetal>();
    case Material::kGlass:
      return fn.template operator()<Material::kGlass>();
    case Material::kBlack:
      return fn.template operator()<Material::kBlack>();
    case Material::kPlain:
      return fn.template operator()<Material::kPlain>();
    case Material::kPaint:
      break;
  }
  return fn.template operator()<Material::kPaint>();
}

// The texture's brightness factor at surface coordinates (u, v), m: the unlit colour is
// base * PatternFactor.
inline float PatternFactor(const SurfaceTexture& t, double u, double v) {
  return WithMaterial(t.material, [&]<Material M>() { return MaterialPattern<M>(t, u, v); });
}

// Brightness from the face orientation: a fixed linear function of the normal, so that the
// faces that meet at a box's vertical edge (+-x against +-y) always differ and the top is
// brightest, as under ceiling lights; constant over a flat face.
inline float FaceBrightness(const Eigen::Vector3d& n) {
  return static_cast<float>(0.55 + 0.12 * n.x() + 0.06 * n.y() + 0.25 * n.z());
}

// A highlight of a light at the camera: (cos angle)^(2^squarings), sharper with more squarings.
// `view` is the direction camera to point, any length.
inline float Highlight(const Eigen::Vector3d& n, const Eigen::Vector3d& view, int squarings) {
  const double facing = -n.dot(view);
  if (facing <= 0) return 0;
  auto c = static_cast<float>(facing / view.norm());
  for (int i = 0; i < squarings; ++i) c *= c;
  return c;
}

// The highlights: metal shines (cos^32), glass glints (cos^128).
inline float MetalHighlight(const Eigen::Vector3d& n, const Eigen::Vector3d& view) {
  return 150.f * Highlight(n, view, 5);
}
inline float GlassHighlight(const Eigen::Vector3d& n, const Eigen::Vector3d& view) {
  return 60.f * Highlight(n, view, 7);
}

// The unlit colour of a surface at surface coordinates uv (m).
Color Albedo(const SurfaceTexture& texture, const Eigen::Vector2d& uv);
Color Albedo(Material material, int surface_id, int face, const Eigen::Vector2d& uv);

// Remembers the newest surface's texture.
class TextureCache {
 public:
  const SurfaceTexture& Get(Material material, int surface_id, int face) {
    if (!valid_ || last_.surface_id != surface_id || last_.face != face ||
        last_.material != material) {
      last_ = MakeSurfaceTexture(material, surface_id, face);
      valid_ = true;
    }
    return last_;
  }

 private:
  SurfaceTexture last_;
  bool valid_ = false;
};

// The lit colour of an opaque surface seen along `view` (camera to point, any length: only
// highlights need it). Plain surfaces are one flat colour per face: no texture and no
// position-dependent term.
Color ShadeOpaque(const SurfacePoint& surface, const Eigen::Vector3d& view);
Color ShadeOpaque(const SurfacePoint& surface, const Eigen::Vector3d& view, TextureCache& cache);

// What a glass pane shows: mostly what is behind it, tinted, plus a faint reflection.
Color ThroughGlass(const SurfacePoint& glass, const Eigen::Vector3d& view, const Color& behind);
Color ThroughGlass(const SurfacePoint& glass, const Eigen::Vector3d& view, const Color& behind,
                   TextureCache& cache);

// Pixels whose ray meets nothing within the colour range.
Color BackgroundColor();

// Packs a colour into 8-bit channels, rounded to nearest and clamped to 0..255.
inline void StoreRgb(const Color& c, std::uint8_t* out) {
#if defined(__SSE2__)
  // Convert all three at once; the two saturating packs do the clamping.
  const __m128i i = _mm_cvtps_epi32(_mm_set_ps(0.f, c.b, c.g, c.r));
  const __m128i p = _mm_packus_epi16(_mm_packs_epi32(i, i), _mm_setzero_si128());
  const auto rgb = static_cast<std::uint32_t>(_mm_cvtsi128_si32(p));
  out[0] = static_cast<std::uint8_t>(rgb);
  out[1] = static_cast<std::uint8_t>(rgb >> 8);
  out[2] = static_cast<std::uint8_t>(rgb >> 16);
#else
  auto q = [](float v) {
    return static_cast<std::uint8_t>(std::nearbyint(std::clamp(v, 0.f, 255.f)));
  };
  out[0] = q(c.r);
  out[1] = q(c.g);
  out[2] = q(c.b);
#endif
}

// StoreRgb for n colours given as 3 n floats (r g b, r g b, ...), with the same rounding and
// clamping, 16 channels at a time.
inline void StoreRgbRow(const float* in, int n, std::uint8_t* out) {
  const int m = 3 * n;
  int i = 0;
#if defined(__SSE2__)
  for (; i + 16 <= m; i += 16) {
    const __m128i a = _mm_cvtps_epi32(_mm_loadu_ps(in + i));
    const __m128i b = _mm_cvtps_epi32(_mm_loadu_ps(in + i + 4));
    const __m128i c = _mm_cvtps_epi32(_mm_loadu_ps(in + i + 8));
    const __m128i d = _mm_cvtps_epi32(_mm_loadu_ps(in + i + 12));
    const __m128i packed = _mm_packus_epi16(_mm_packs_epi32(a, b), _mm_packs_epi32(c, d));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + i), packed);
  }
  for (; i < m; ++i) {
    const int k = _mm_cvtss_si32(_mm_set_ss(in[i]));  // INT_MIN for NaN, as the packs take it
    out[i] = static_cast<std::uint8_t>(std::clamp(k, 0, 255));
  }
#else
  for (; i < m; i += 3) StoreRgb({in[i], in[i + 1], in[i + 2]}, out + i);
#endif
}

}  // namespace autochair::hw::sim
