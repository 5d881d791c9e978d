#include "hw/sim/camera/frame_shader.h"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "hw/sim/camera/cpu_features.h"

namespace autochair::hw::sim {
FrameShader::FrameShader(const RayCaster& caster, std::span<const Primitive> dynamic)
    : caster_(caster),
      slots_((caster.primitives().size() + dynamic.size()) * kFacesPerPrimitive + 1, kUnknown),
      sides_(caster.primitives().size() + dynamic.size(), kUnknown) {}

FrameShader::Face FrameShader::MakeFace(const Primitive& p, int face) const {
  Face f;
  f.texture = MakeSurfaceTexture(p.material, p.surface_id, face);
  f.normal = FaceNormal(p, face, Eigen::Vector3d(p.cx, p.cy, p.z0));
  f.lit = Scaled(f.texture.base, FaceBrightness(f.normal));
  if (p.kind == Primitive::Kind::kCylinder) {  // a cap: uv = (x - cx, y - cy)
    f.ux = 1;
    f.u0 = -p.cx;
    f.vy = 1;
    f.v0 = -p.cy;
    return f;
  }
  // The box frame's coordinates, as RayCaster::Describe takes them: l.x along the box,
  // l.y across it, z up.
  const double c = p.cos_yaw;
  const double s = p.sin_yaw;
  const double lx0 = -(c * p.cx + s * p.cy);
  const double ly0 = s * p.cx - c * p.cy;
  if (face < 2) {  // uv = (l.y, z)
    f.ux = -s;
    f.uy = c;
    f.u0 = ly0;
    f.vz = 1;
  } else if (face < 4) {  // uv = (l.x, z)
    f.ux = c;
    f.uy = s;
    f.u0 = lx0;
    f.vz = 1;
  } else {  // uv = (l.x, l.y)
    f.ux = c;
    f.uy = s;
    f.u0 = lx0;
    f.vx = -s;
    f.vy = c;
    f.v0 = ly0;
  }
  return f;
}

FrameShader::Face FrameShader::MakeFloorFace() const {
  Face f;
  f.texture = MakeSurfaceTexture(caster_.floor_material(), kFloorSurfaceId, 0);
  f.lit = Scaled(f.texture.base, FaceBrightness(f.normal));
  f.ux = 1;
  f.vy = 1;
  return f;
}

int FrameShader::BuildFace(const RawHit& hit, int slot) {
  faces_.push_back(hit.primitive == nullptr ? MakeFloorFace() : MakeFace(*hit.primitive, hit.face));
  slots_[slot] = static_cast<int>(faces_.size()) - 1;
  return slots_[slot];
}

const SurfaceTexture& FrameShader::SideTexture(const Primitive& p) {
  int& side = sides_[p.index];
  if (side == kUnknown) {
    side_textures_.push_back(MakeSurfaceTexture(p.material, p.surface_id, kCylinderSide));
    side = static_cast<int>(side_textures_.size()) - 1;
  }
  return side_textures_[side];
}

template <Material M>
Color FrameShader::ShadeSideAs(const Primitive& p, const SurfaceTexture& t, double hit_t,
                               const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  // The same arithmetic as Describe and ShadeOpaque, so the colours are the same bytes.
  const Eigen::Vector3d point = o + hit_t * d;
  const Eigen::Vector3d normal = FaceNormal(p, kCylinderSide, point);
  const LocalOrigin l = ToLocal(p, point);
  Color c = Scaled(Scaled(t.base, FaceBrightness(normal)),
                   MaterialPattern<M>(t, PseudoAngle(l.x, l.y) * p.hx, l.z));
  if constexpr (M == Material::kMetal) {
    const float h = MetalHighlight(normal, d);
    c = {c.r + h, c.g + h, c.b + h};
  }
  return c;
}

Color FrameShader::ShadeCylinderSide(const RawHit& hit, const Eigen::Vector3d& o,
                                     const Eigen::Vector3d& d) {
  const Primitive& p = *hit.primitive;
  const SurfaceTexture& t = SideTexture(p);
  return WithMaterial(p.material, [&]<Material M>() { return ShadeSideAs<M>(p, t, hit.t, o, d); });
}

Color FrameShader::ShadeGeneral(const RawHit& hit, const Eigen::Vector3d& o,
                                const Eigen::Vector3d& d) {
  return ShadeOpaque(caster_.Describe(hit, o, d), d, general_);
}

namespace {

#if defined(__SSE2__)
// Materials whose cell is (floor(u s), floor(v s)) for one scale s: CellAt's arithmetic, two
// pixels at a time below.
template <Material M>
constexpr bool kUniformCells =
    M == Material::kPaint || M == Material::kFabric || M == Material::kBlack;
template <Material M>
constexpr double kCellScale = M == Material::kPaint    ? 25.0
                              : M == Material::kFabric ? 100.0
                                                       : 12.5;

// FloorToInt of two values, with the same min, max, add and truncation.
inline __m128i FloorToInt2(__m128d x) {
  constexpr double kShift = 1048576.0;
  x = _mm_min_pd(x, _mm_set1_pd(kShift - 1));
  x = _mm_max_pd(x, _mm_set1_pd(-kShift));
  return _mm_sub_epi32(_mm_cvttpd_epi32(_mm_add_pd(x, _mm_set1_pd(kShift))),
                       _mm_set1_epi32(static_cast<int>(kShift)));
}

// The low 32 bits of four 32-bit products (SSE4.1's pmulld, from SSE2's two-lane multiply).
inline __m128i MulLo32(__m128i a, __m128i b) {
  const __m128i even = _mm_mul_epu32(a, b);
  const __m128i odd = _mm_mul_epu32(_mm_srli_epi64(a, 32), _mm_srli_epi64(b, 32));
  return _mm_unpacklo_epi32(_mm_shuffle_epi32(even, _MM_SHUFFLE(0, 0, 2, 0)),
                            _mm_shuffle_epi32(odd, _MM_SHUFFLE(0, 0, 2, 0)));
}

// texture_detail::CellValue of four (key, ix, iy) lanes: the same integer steps, so the same
// values.
inline __m128 CellValue4(__m128i key, __m128i ix, __m128i iy) {
  __m128i h = _mm_xor_si128(_mm_xor_si128(key, MulLo32(ix, _mm_set1_epi32(0x9e3779b1U))),
                            MulLo32(iy, _mm_set1_epi32(0x85ebca77U)));
  h = _mm_xor_si128(h, _mm_srli_epi32(h, 16));
  h = MulLo32(h, _mm_set1_epi32(0x7feb352dU));
  h = _mm_xor_si128(h, _mm_srli_epi32(h, 15));
  h = MulLo32(h, _mm_set1_epi32(static_cast<int>(0x846ca68bU)));
  h = _mm_xor_si128(h, _mm_srli_epi32(h, 16));
  return _mm_mul_ps(_mm_cvtepi32_ps(_mm_srli_epi32(h, 8)), _mm_set1_ps(1.0f / 16777216.0f));
}
#endif

#if defined(__x86_64__)
// A face's shading constants, for the wide paint and wood loops below.
struct PaintFace {
  double ux, uy, u0, vx, vy, vz, v0;
  float lit[3];
  std::uint32_t coarse_key, fine_key;
};

template <class Face>
PaintFace FaceConstants(const Face& f) {
  return {f.ux,
          f.uy,
          f.u0,
          f.vx,
          f.vy,
          f.vz,
          f.v0,
          {f.lit.r, f.lit.g, f.lit.b},
          f.texture.keys[0],
          f.texture.keys[1]};
}

// FloorToInt2 for four values.
[[gnu::target("avx2")]] inline __m128i FloorToInt4(__m256d x) {
  constexpr double kShift = 1048576.0;
  x = _mm256_min_pd(x, _mm256_set1_pd(kShift - 1));
  x = _mm256_max_pd(x, _mm256_set1_pd(-kShift));
  return _mm_sub_epi32(_mm256_cvttpd_epi32(_mm256_add_pd(x, _mm256_set1_pd(kShift))),
                       _mm_set1_epi32(static_cast<int>(kShift)));
}

// CellValue4 for eight lanes.
[[gnu::target("avx2")]] inline __m256 CellValue8(__m256i key, __m256i ix, __m256i iy) {
  __m256i h = _mm256_xor_si256(
      _mm256_xor_si256(key, _mm256_mullo_epi32(ix, _mm256_set1_epi32(0x9e3779b1U))),
      _mm256_mullo_epi32(iy, _mm256_set1_epi32(0x85ebca77U)));
  h = _mm256_xor_si256(h, _mm256_srli_epi32(h, 16));
  h = _mm256_mullo_epi32(h, _mm256_set1_epi32(0x7feb352dU));
  h = _mm256_xor_si256(h, _mm256_srli_epi32(h, 15));
  h = _mm256_mullo_epi32(h, _mm256_set1_epi32(static_cast<int>(0x846ca68bU)));
  h = _mm256_xor_si256(h, _mm256_srli_epi32(h, 16));
  return _mm256_mul_ps(_mm256_cvtepi32_ps(_mm256_srli_epi32(h, 8)),
                       _mm256_set1_ps(1.0f / 16777216.0f));
}

// The paint cells (fine, 4 cm) of pixels i..i+3: the SSE2 cells2's arithmetic four wide.
// With `columns` the values are loaded four at once from them, else gathered from hits and rays.
[[gnu::target("avx2")]] inline void PaintCells4(const PaintFace& f, const RawHit* hits,
                                                const PixelRay* rays,
                                                const FrameShader::RunColumns* columns,
                                                const __m256d o[3], int i, __m128i* a, __m128i* b) {
  __m256d t, dx, dy, dz;
  if (columns != nullptr) {
    t = _mm256_loadu_pd(columns->t + i);
    dx = _mm256_loadu_pd(columns->d[0] + i);
    dy = _mm256_loadu_pd(columns->d[1] + i);
    dz = _mm256_loadu_pd(columns->d[2] + i);
  } else {
    t = _mm256_set_pd(hits[i + 3].t, hits[i + 2].t, hits[i + 1].t, hits[i].t);
    const PixelRay* r = rays + i;
    dx = _mm256_set_pd(r[3].d.x(), r[2].d.x(), r[1].d.x(), r[0].d.x());
    dy = _mm256_set_pd(r[3].d.y(), r[2].d.y(), r[1].d.y(), r[0].d.y());
    dz = _mm256_set_pd(r[3].d.z(), r[2].d.z(), r[1].d.z(), r[0].d.z());
  }
  const __m256d x = _mm256_add_pd(o[0], _mm256_mul_pd(t, dx));
  const __m256d y = _mm256_add_pd(o[1], _mm256_mul_pd(t, dy));
  const __m256d z = _mm256_add_pd(o[2], _mm256_mul_pd(t, dz));
  const __m256d u = _mm256_add_pd(
      _mm256_add_pd(_mm256_mul_pd(_mm256_set1_pd(f.ux), x), _mm256_mul_pd(_mm256_set1_pd(f.uy), y)),
      _mm256_set1_pd(f.u0));
  const __m256d v =
      _mm256_add_pd(_mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(_mm256_set1_pd(f.vx), x),
                                                _mm256_mul_pd(_mm256_set1_pd(f.vy), y)),
                                  _mm256_mul_pd(_mm256_set1_pd(f.vz), z)),
                    _mm256_set1_pd(f.v0));
  const __m256d scale = _mm256_set1_pd(25.0);  // kCellScale<kPaint>
  *a = FloorToInt4(_mm256_mul_pd(u, scale));
  *b = FloorToInt4(_mm256_mul_pd(v, scale));
}

// The paint loop of ShadeFaceRun eight pixels at a time from pixel `start`: the same values in
// the same order, so the same bits. Returns where it stopped (start plus a multiple of 8).
[[gnu::target("avx2")]] int ShadePaintAvx2(const PaintFace& f, const RawHit* hits,
                                           const PixelRay* rays,
                                           const FrameShader::RunColumns* columns, int start, int n,
                                           const Eigen::Vector3d& o, float* rgb) {
  const __m256d origin[3] = {_mm256_set1_pd(o.x()), _mm256_set1_pd(o.y()), _mm256_set1_pd(o.z())};
  const __m256i fine_key = _mm256_set1_epi32(static_cast<int>(f.fine_key));
  const __m256i coarse_key = _mm256_set1_epi32(static_cast<int>(f.coarse_key));
  const __m256i last = _mm256_set1_epi32(7);
  __m256i memo_a = _mm256_setzero_si256(), memo_b = _mm256_setzero_si256();
  __m256 memo_value = _mm256_setzero_ps();
  bool have_memo = false;
  const float r = f.lit[0], g = f.lit[1], b = f.lit[2];
  const __m256 lit0 = _mm256_setr_ps(r, g, b, r, g, b, r, g);
  const __m256 lit1 = _mm256_setr_ps(b, r, g, b, r, g, b, r);
  const __m256 lit2 = _mm256_setr_ps(g, b, r, g, b, r, g, b);
  const __m256i spread0 = _mm256_setr_epi32(0, 0, 0, 1, 1, 1, 2, 2);
  const __m256i spread1 = _mm256_setr_epi32(2, 3, 3, 3, 4, 4, 4, 5);
  const __m256i spread2 = _mm256_setr_epi32(5, 5, 6, 6, 6, 7, 7, 7);
  int i = start;
  for (; i + 8 <= n; i += 8) {
    __m128i a0, b0, a1, b1;
    PaintCells4(f, hits, rays, columns, origin, i, &a0, &b0);
    PaintCells4(f, hits, rays, columns, origin, i + 4, &a1, &b1);
    const __m256i a = _mm256_set_m128i(a1, a0);
    const __m256i bb = _mm256_set_m128i(b1, b0);
    const __m256i ca = _mm256_srai_epi32(a, 3);
    const __m256i cb = _mm256_srai_epi32(bb, 3);
    const __m256 fine = CellValue8(fine_key, a, bb);
    const int same = _mm256_movemask_epi8(
        _mm256_and_si256(_mm256_cmpeq_epi32(ca, memo_a), _mm256_cmpeq_epi32(cb, memo_b)));
    __m256 coarse = memo_value;
    if (!have_memo || same != -1) {
      coarse = CellValue8(coarse_key, ca, cb);
      memo_a = _mm256_permutevar8x32_epi32(ca, last);
      memo_b = _mm256_permutevar8x32_epi32(cb, last);
      memo_value = _mm256_permutevar8x32_ps(coarse, last);
      have_memo = true;
    }
    // 0.86f + 0.18f * coarse + 0.08f * fine, as written; then Scaled(f.lit, p) as 24 floats.
    const __m256 p = _mm256_add_ps(
        _mm256_add_ps(_mm256_set1_ps(0.86f), _mm256_mul_ps(_mm256_set1_ps(0.18f), coarse)),
        _mm256_mul_ps(_mm256_set1_ps(0.08f), fine));
    float* out = rgb + 3 * i;
    _mm256_storeu_ps(out, _mm256_mul_ps(lit0, _mm256_permutevar8x32_ps(p, spread0)));
    _mm256_storeu_ps(out + 8, _mm256_mul_ps(lit1, _mm256_permutevar8x32_ps(p, spread1)));
    _mm256_storeu_ps(out + 16, _mm256_mul_ps(lit2, _mm256_permutevar8x32_ps(p, spread2)));
  }
  return i;
}

// The AVX-512 loop below. AVX-512 brings FMA, into which the compiler would fuse the products
// and sums: contraction is off for these functions, so they round as the SSE2 loops do.
#pragma GCC push_options
// GCC 12 warns falsely inside its AVX-512 headers (its bug 105593).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC optimize("fp-contract=off")
#define AUTOCHAIR_AVX512 gnu::target("avx512f,avx512dq,avx512bw,avx512vl")

// FloorToInt2 for eight values.
[[AUTOCHAIR_AVX512]] inline __m256i FloorToInt8(__m512d x) {
  constexpr double kShift = 1048576.0;
  x = _mm512_min_pd(x, _mm512_set1_pd(kShift - 1));
  x = _mm512_max_pd(x, _mm512_set1_pd(-kShift));
  return _mm256_sub_epi32(_mm512_cvttpd_epi32(_mm512_add_pd(x, _mm512_set1_pd(kShift))),
                          _mm256_set1_epi32(static_cast<int>(kShift)));
}

// CellValue4 for sixteen lanes.
[[AUTOCHAIR_AVX512]] inline __m512 CellValue16(__m512i key, __m512i ix, __m512i iy) {
  __m512i h = _mm512_xor_si512(
      _mm512_xor_si512(key, _mm512_mullo_epi32(ix, _mm512_set1_epi32(0x9e3779b1U))),
      _mm512_mullo_epi32(iy, _mm512_set1_epi32(0x85ebca77U)));
  h = _mm512_xor_si512(h, _mm512_srli_epi32(h, 16));
  h = _mm512_mullo_epi32(h, _mm512_set1_epi32(0x7feb352dU));
  h = _mm512_xor_si512(h, _mm512_srli_epi32(h, 15));
  h = _mm512_mullo_epi32(h, _mm512_set1_epi32(static_cast<int>(0x846ca68bU)));
  h = _mm512_xor_si512(h, _mm512_srli_epi32(h, 16));
  return _mm512_mul_ps(_mm512_cvtepi32_ps(_mm512_srli_epi32(h, 8)),
                       _mm512_set1_ps(1.0f / 16777216.0f));
}

// A face's surface coordinates (u, v) at pixels i..i+7, from the columns: PaintCells4's
// arithmetic eight wide. The lanes outside `lanes` get those of t = 0 (and are not to be stored).
[[AUTOCHAIR_AVX512]] inline void FaceUv8(const PaintFace& f, const FrameShader::RunColumns& columns,
                                         const __m512d o[3], int i, __mmask8 lanes, __m512d* u,
                                         __m512d* v) {
  const __m512d t = _mm512_maskz_loadu_pd(lanes, columns.t + i);
  const __m512d x =
      _mm512_add_pd(o[0], _mm512_mul_pd(t, _mm512_maskz_loadu_pd(lanes, columns.d[0] + i)));
  const __m512d y =
      _mm512_add_pd(o[1], _mm512_mul_pd(t, _mm512_maskz_loadu_pd(lanes, columns.d[1] + i)));
  const __m512d z =
      _mm512_add_pd(o[2], _mm512_mul_pd(t, _mm512_maskz_loadu_pd(lanes, columns.d[2] + i)));
  *u = _mm512_add_pd(
      _mm512_add_pd(_mm512_mul_pd(_mm512_set1_pd(f.ux), x), _mm512_mul_pd(_mm512_set1_pd(f.uy), y)),
      _mm512_set1_pd(f.u0));
  *v = _mm512_add_pd(_mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(_mm512_set1_pd(f.vx), x),
                                                 _mm512_mul_pd(_mm512_set1_pd(f.vy), y)),
                                   _mm512_mul_pd(_mm512_set1_pd(f.vz), z)),
                     _mm512_set1_pd(f.v0));
}

// PaintCells4 for pixels i..i+7, from the columns.
[[AUTOCHAIR_AVX512]] inline void PaintCells8(const PaintFace& f,
                                             const FrameShader::RunColumns& columns,
                                             const __m512d o[3], int i, __mmask8 lanes, __m256i* a,
                                             __m256i* b) {
  __m512d u, v;
  FaceUv8(f, columns, o, i, lanes, &u, &v);
  const __m512d scale = _mm512_set1_pd(25.0);  // kCellScale<kPaint>
  *a = FloorToInt8(_mm512_mul_pd(u, scale));
  *b = FloorToInt8(_mm512_mul_pd(v, scale));
}

// CellAt<kWood> of pixels i..i+7, from the columns: board (a), board row (b), grain line (c).
[[AUTOCHAIR_AVX512]] inline void WoodCells8(const PaintFace& f,
                                            const FrameShader::RunColumns& columns,
                                            const __m512d o[3], int i, __mmask8 lanes, __m256i* a,
                                            __m256i* b, __m256i* c) {
  __m512d u, v;
  FaceUv8(f, columns, o, i, lanes, &u, &v);
  const __m256i board_row =
      _mm256_srai_epi32(FloorToInt8(_mm512_mul_pd(v, _mm512_set1_pd(62.5))), 3);
  const __m256i along = _mm256_add_epi32(FloorToInt8(_mm512_mul_pd(u, _mm512_set1_pd(62.5))),
                                         _mm256_mullo_epi32(board_row, _mm256_set1_epi32(23)));
  *a = _mm256_srai_epi32(along, 6);
  *b = board_row;
  *c = FloorToInt8(_mm512_mul_pd(v, _mm512_set1_pd(250.0)));
}

// Bit k of the result: float k of a group's 48 outputs (pixel k / 3, channel k % 3) lies within
// its `count` pixels.
inline std::uint64_t StoredFloats(int count) {
  return count == 16 ? ~0ULL : (1ULL << (3 * count)) - 1;
}

// Scaled(lit, p) of sixteen pixels, stored as 48 floats r g b r g b ... under `stored`.
[[AUTOCHAIR_AVX512]] inline void StoreLit16(const float lit[3], __m512 p, std::uint64_t stored,
                                            float* out) {
  const float r = lit[0], g = lit[1], b = lit[2];
  const __m512 lit0 = _mm512_setr_ps(r, g, b, r, g, b, r, g, b, r, g, b, r, g, b, r);
  const __m512 lit1 = _mm512_setr_ps(g, b, r, g, b, r, g, b, r, g, b, r, g, b, r, g);
  const __m512 lit2 = _mm512_setr_ps(b, r, g, b, r, g, b, r, g, b, r, g, b, r, g, b);
  const __m512i spread0 = _mm512_setr_epi32(0, 0, 0, 1, 1, 1, 2, 2, 2, 3, 3, 3, 4, 4, 4, 5);
  const __m512i spread1 = _mm512_setr_epi32(5, 5, 6, 6, 6, 7, 7, 7, 8, 8, 8, 9, 9, 9, 10, 10);
  const __m512i spread2 =
      _mm512_setr_epi32(10, 11, 11, 11, 12, 12, 12, 13, 13, 13, 14, 14, 14, 15, 15, 15);
  _mm512_mask_storeu_ps(out, static_cast<__mmask16>(stored),
                        _mm512_mul_ps(lit0, _mm512_permutexvar_ps(spread0, p)));
  _mm512_mask_storeu_ps(out + 16, static_cast<__mmask16>(stored >> 16),
                        _mm512_mul_ps(lit1, _mm512_permutexvar_ps(spread1, p)));
  _mm512_mask_storeu_ps(out + 32, static_cast<__mmask16>(stored >> 32),
                        _mm512_mul_ps(lit2, _mm512_permutexvar_ps(spread2, p)));
}

// The wood loop of ShadeFaceRun sixteen pixels at a time, from the columns, the last up to
// fifteen masked: CellAt<kWood> and CellPattern<kWood> with both hashes in every lane (no memo
// per cell), the same values in the same order, so the same bits. Shades all n.
[[AUTOCHAIR_AVX512]] int ShadeWoodAvx512(const PaintFace& f, const FrameShader::RunColumns& columns,
                                         int n, const Eigen::Vector3d& o, float* rgb) {
  const __m512d origin[3] = {_mm512_set1_pd(o.x()), _mm512_set1_pd(o.y()), _mm512_set1_pd(o.z())};
  const __m512i fine_key = _mm512_set1_epi32(static_cast<int>(f.fine_key));
  const __m512i coarse_key = _mm512_set1_epi32(static_cast<int>(f.coarse_key));
  for (int i = 0; i < n; i += 16) {
    const int count = n - i < 16 ? n - i : 16;
    const auto lanes = static_cast<std::uint32_t>(count == 16 ? 0xffffu : (1u << count) - 1);
    __m256i a0, b0, c0, a1, b1, c1;
    WoodCells8(f, columns, origin, i, static_cast<__mmask8>(lanes), &a0, &b0, &c0);
    WoodCells8(f, columns, origin, i + 8, static_cast<__mmask8>(lanes >> 8), &a1, &b1, &c1);
    const __m512i a = _mm512_inserti64x4(_mm512_castsi256_si512(a0), a1, 1);
    const __m512i b = _mm512_inserti64x4(_mm512_castsi256_si512(b0), b1, 1);
    const __m512i c = _mm512_inserti64x4(_mm512_castsi256_si512(c0), c1, 1);
    // tone = 0.78f + 0.30f * coarse; tone * (0.90f + 0.14f * fine), as written.
    const __m512 tone = _mm512_add_ps(
        _mm512_set1_ps(0.78f), _mm512_mul_ps(_mm512_set1_ps(0.30f), CellValue16(coarse_key, a, b)));
    const __m512 p = _mm512_mul_ps(
        tone, _mm512_add_ps(_mm512_set1_ps(0.90f),
                            _mm512_mul_ps(_mm512_set1_ps(0.14f), CellValue16(fine_key, a, c))));
    StoreLit16(f.lit, p, StoredFloats(count), rgb + 3 * i);
  }
  return n;
}

// ShadePaintAvx2's loop sixteen pixels at a time, from the columns, the last up to fifteen with
// masked loads and stores: the same values in the same order, so the same bits. Shades all n.
[[AUTOCHAIR_AVX512]] int ShadePaintAvx512(const PaintFace& f,
                                          const FrameShader::RunColumns& columns, int n,
                                          const Eigen::Vector3d& o, float* rgb) {
  const __m512d origin[3] = {_mm512_set1_pd(o.x()), _mm512_set1_pd(o.y()), _mm512_set1_pd(o.z())};
  const __m512i fine_key = _mm512_set1_epi32(static_cast<int>(f.fine_key));
  const __m512i coarse_key = _mm512_set1_epi32(static_cast<int>(f.coarse_key));
  const __m512i last = _mm512_set1_epi32(15);
  __m512i memo_a = _mm512_setzero_si512(), memo_b = _mm512_setzero_si512();
  __m512 memo_value = _mm512_setzero_ps();
  bool have_memo = false;
  for (int i = 0; i < n; i += 16) {
    const int count = n - i < 16 ? n - i : 16;
    const bool full = count == 16;
    const auto lanes = static_cast<std::uint32_t>(full ? 0xffffu : (1u << count) - 1);
    __m256i a0, b0, a1, b1;
    PaintCells8(f, columns, origin, i, static_cast<__mmask8>(lanes), &a0, &b0);
    PaintCells8(f, columns, origin, i + 8, static_cast<__mmask8>(lanes >> 8), &a1, &b1);
    const __m512i a = _mm512_inserti64x4(_mm512_castsi256_si512(a0), a1, 1);
    const __m512i bb = _mm512_inserti64x4(_mm512_castsi256_si512(b0), b1, 1);
    const __m512i ca = _mm512_srai_epi32(a, 3);
    const __m512i cb = _mm512_srai_epi32(bb, 3);
    const __m512 fine = CellValue16(fine_key, a, bb);
    const __mmask16 same =
        _mm512_cmpeq_epi32_mask(ca, memo_a) & _mm512_cmpeq_epi32_mask(cb, memo_b);
    __m512 coarse = memo_value;
    // The last, partial group always hashes its coarse cells (its unused lanes would spoil the
    // memo).
    if (!have_memo || same != 0xffff || !full) {
      coarse = CellValue16(coarse_key, ca, cb);
      memo_a = _mm512_permutexvar_epi32(last, ca);
      memo_b = _mm512_permutexvar_epi32(last, cb);
      memo_value = _mm512_permutexvar_ps(last, coarse);
      have_memo = true;
    }
    // 0.86f + 0.18f * coarse + 0.08f * fine, as written; then Scaled(f.lit, p) as 48 floats.
    const __m512 p = _mm512_add_ps(
        _mm512_add_ps(_mm512_set1_ps(0.86f), _mm512_mul_ps(_mm512_set1_ps(0.18f), coarse)),
        _mm512_mul_ps(_mm512_set1_ps(0.08f), fine));
    StoreLit16(f.lit, p, StoredFloats(count), rgb + 3 * i);
  }
  return n;
}

#undef AUTOCHAIR_AVX512
#pragma GCC diagnostic pop
#pragma GCC pop_options
#endif

}  // namespace

template <Material M>
void FrameShader::ShadeFaceRun(const Face& f, const RawHit* hits, const PixelRay* rays, int n,
                               const Eigen::Vector3d& o, float* rgb, const RunColumns* columns) {
  PatternCell cell;
  Color color = f.lit;  // Scaled(f.lit, pattern of `cell`)
  bool have_cell = false;
  // The colour of a pixel in cell `here`, recomputed only when the cell changes.
  auto colour_of = [&](const PatternCell& here) {
    if (!have_cell || !(here == cell)) {
      cell = here;
      color = Scaled(f.lit, texture_detail::CellPattern<M>(f.texture, cell));
      have_cell = true;
    }
    return color;
  };
  auto store = [&](int i, const Color& c) {
    rgb[3 * i] = c.r;
    rgb[3 * i + 1] = c.g;
    rgb[3 * i + 2] = c.b;
  };
  int i = 0;
#if defined(__x86_64__)
  if constexpr (M == Material::kWood) {
    if (UseAvx512() && columns != nullptr) {
      i = ShadeWoodAvx512(FaceConstants(f), *columns, n, o, rgb);
    }
  }
#endif
#if defined(__SSE2__)
  if constexpr (kUniformCells<M>) {
    // Shade's arithmetic for two pixels at once: the same products and sums in the same
    // order, so the same bits.
    const __m128d ox = _mm_set1_pd(o.x()), oy = _mm_set1_pd(o.y()), oz = _mm_set1_pd(o.z());
    const __m128d ux = _mm_set1_pd(f.ux), uy = _mm_set1_pd(f.uy), u0 = _mm_set1_pd(f.u0);
    const __m128d vx = _mm_set1_pd(f.vx), vy = _mm_set1_pd(f.vy), vz = _mm_set1_pd(f.vz);
    const __m128d v0 = _mm_set1_pd(f.v0), scale = _mm_set1_pd(kCellScale<M>);
    const __m128i paint_keys =
        _mm_set_epi32(static_cast<int>(f.texture.keys[0]), static_cast<int>(f.texture.keys[0]),
                      static_cast<int>(f.texture.keys[1]), static_cast<int>(f.texture.keys[1]));
    // The cells of pixels i, i + 1: lanes 0, 1 of *a (from u) and *b (from v).
    auto cells2 = [&](int i, __m128i* a, __m128i* b) {
      const __m128d t = _mm_set_pd(hits[i + 1].t, hits[i].t);
      const Eigen::Vector3d& d0 = rays[i].d;
      const Eigen::Vector3d& d1 = rays[i + 1].d;
      const __m128d x = _mm_add_pd(ox, _mm_mul_pd(t, _mm_set_pd(d1.x(), d0.x())));
      const __m128d y = _mm_add_pd(oy, _mm_mul_pd(t, _mm_set_pd(d1.y(), d0.y())));
      const __m128d z = _mm_add_pd(oz, _mm_mul_pd(t, _mm_set_pd(d1.z(), d0.z())));
      const __m128d u = _mm_add_pd(_mm_add_pd(_mm_mul_pd(ux, x), _mm_mul_pd(uy, y)), u0);
      const __m128d v = _mm_add_pd(
          _mm_add_pd(_mm_add_pd(_mm_mul_pd(vx, x), _mm_mul_pd(vy, y)), _mm_mul_pd(vz, z)), v0);
      *a = FloorToInt2(_mm_mul_pd(u, scale));
      *b = FloorToInt2(_mm_mul_pd(v, scale));
    };
    if constexpr (M == Material::kPaint) {
#if defined(__x86_64__)
      if (UseAvx2()) {
        const PaintFace pf = FaceConstants(f);
        if (UseAvx512() && columns != nullptr) i = ShadePaintAvx512(pf, *columns, n, o, rgb);
        i = ShadePaintAvx2(pf, hits, rays, columns, i, n, o, rgb);
      }
#endif
      // Four pixels at a time: their four fine cells hashed at once, and the coarse cell (8 x 8
      // fine ones, so mostly shared by all four and by the previous four) hashed only when one
      // of them leaves the last coarse cell.
      const __m128i fine_key = _mm_set1_epi32(static_cast<int>(f.texture.keys[1]));
      const __m128i coarse_key = _mm_set1_epi32(static_cast<int>(f.texture.keys[0]));
      __m128i memo_a = _mm_set1_epi32(0), memo_b = _mm_set1_epi32(0);
      __m128 memo_value = _mm_setzero_ps();
      bool have_memo = false;
      const __m128 lit0 = _mm_setr_ps(f.lit.r, f.lit.g, f.lit.b, f.lit.r);
      const __m128 lit1 = _mm_setr_ps(f.lit.g, f.lit.b, f.lit.r, f.lit.g);
      const __m128 lit2 = _mm_setr_ps(f.lit.b, f.lit.r, f.lit.g, f.lit.b);
      for (; i + 4 <= n; i += 4) {
        __m128i a01, b01, a23, b23;
        cells2(i, &a01, &b01);
        cells2(i + 2, &a23, &b23);
        const __m128i a = _mm_unpacklo_epi64(a01, a23);
        const __m128i b = _mm_unpacklo_epi64(b01, b23);
        const __m128i ca = _mm_srai_epi32(a, 3);
        const __m128i cb = _mm_srai_epi32(b, 3);
        const __m128 fine = CellValue4(fine_key, a, b);
        const int same = _mm_movemask_epi8(
            _mm_and_si128(_mm_cmpeq_epi32(ca, memo_a), _mm_cmpeq_epi32(cb, memo_b)));
        __m128 coarse = memo_value;
        if (!have_memo || same != 0xffff) {
          coarse = CellValue4(coarse_key, ca, cb);
          memo_a = _mm_shuffle_epi32(ca, _MM_SHUFFLE(3, 3, 3, 3));
          memo_b = _mm_shuffle_epi32(cb, _MM_SHUFFLE(3, 3, 3, 3));
          memo_value = _mm_shuffle_ps(coarse, coarse, _MM_SHUFFLE(3, 3, 3, 3));
          have_memo = true;
        }
        // 0.86f + 0.18f * coarse + 0.08f * fine, evaluated as written; then Scaled(f.lit, p)
        // for the four pixels as twelve floats r g b r | g b r g | b r g b.
        const __m128 p =
            _mm_add_ps(_mm_add_ps(_mm_set1_ps(0.86f), _mm_mul_ps(_mm_set1_ps(0.18f), coarse)),
                       _mm_mul_ps(_mm_set1_ps(0.08f), fine));
        float* out = rgb + 3 * i;
        _mm_storeu_ps(out, _mm_mul_ps(lit0, _mm_shuffle_ps(p, p, _MM_SHUFFLE(1, 0, 0, 0))));
        _mm_storeu_ps(out + 4, _mm_mul_ps(lit1, _mm_shuffle_ps(p, p, _MM_SHUFFLE(2, 2, 1, 1))));
        _mm_storeu_ps(out + 8, _mm_mul_ps(lit2, _mm_shuffle_ps(p, p, _MM_SHUFFLE(3, 3, 3, 2))));
      }
    }
    for (; i + 2 <= n; i += 2) {
      __m128i a, b;
      cells2(i, &a, &b);
      if constexpr (M == Material::kPaint) {
        // CellPattern<kPaint> for both pixels without a branch per cell (a cell spans a few
        // pixels, so "same cell as before" is a coin toss for the branch predictor): lanes
        // [fine 0, fine 1, coarse 0, coarse 1], the coarse cells the fine ones shifted by 3.
        const __m128i ix = _mm_unpacklo_epi64(a, _mm_srai_epi32(a, 3));
        const __m128i iy = _mm_unpacklo_epi64(b, _mm_srai_epi32(b, 3));
        const __m128 value = CellValue4(paint_keys, ix, iy);
        const __m128 coarse = _mm_movehl_ps(value, value);
        // 0.86f + 0.18f * coarse + 0.08f * fine, evaluated as written.
        const __m128 pattern =
            _mm_add_ps(_mm_add_ps(_mm_set1_ps(0.86f), _mm_mul_ps(_mm_set1_ps(0.18f), coarse)),
                       _mm_mul_ps(_mm_set1_ps(0.08f), value));
        store(i, Scaled(f.lit, _mm_cvtss_f32(pattern)));
        store(i + 1, Scaled(f.lit, _mm_cvtss_f32(_mm_shuffle_ps(pattern, pattern, 1))));
      } else {
        alignas(16) std::int32_t ab[8];
        _mm_store_si128(reinterpret_cast<__m128i*>(ab), a);
        _mm_store_si128(reinterpret_cast<__m128i*>(ab + 4), b);
        store(i, colour_of({ab[0], ab[4], 0}));
        store(i + 1, colour_of({ab[1], ab[5], 0}));
      }
    }
  }
#endif
  for (; i < n; ++i) {
    const Eigen::Vector3d& d = rays[i].d;
    // Shade's arithmetic, term for term, so the colours are the same bytes.
    const double t = hits[i].t;
    const double x = o.x() + t * d.x();
    const double y = o.y() + t * d.y();
    const double z = o.z() + t * d.z();
    Color c = f.lit;
    if constexpr (kHasPattern<M>) {
      c = colour_of(texture_detail::CellAt<M>(f.ux * x + f.uy * y + f.u0,
                                              f.vx * x + f.vy * y + f.vz * z + f.v0));
    } else {
      c = Scaled(f.lit, 1.0f);
    }
    if constexpr (M == Material::kMetal) {
      const float h = MetalHighlight(f.normal, d);
      c = {c.r + h, c.g + h, c.b + h};
    }
    store(i, c);
  }
}

void FrameShader::ShadeRun(const RawHit* hits, const PixelRay* rays, int n,
                           const Eigen::Vector3d& o, float* rgb, const RunColumns* columns) {
  const int index = FaceIndex(hits[0]);
  if (index == kSide) {  // a cylinder's side: the material chosen once per run
    const Primitive& p = *hits[0].primitive;
    const SurfaceTexture& t = SideTexture(p);
    WithMaterial(p.material, [&]<Material M>() {
      for (int i = 0; i < n; ++i) {
        const Color c = ShadeSideAs<M>(p, t, hits[i].t, o, rays[i].d);
        rgb[3 * i] = c.r;
        rgb[3 * i + 1] = c.g;
        rgb[3 * i + 2] = c.b;
      }
    });
    return;
  }
  if (index < 0) {  // rare: pixel by pixel
    for (int i = 0; i < n; ++i) {
      const Color c = Shade(hits[i], o, rays[i].d);
      rgb[3 * i] = c.r;
      rgb[3 * i + 1] = c.g;
      rgb[3 * i + 2] = c.b;
    }
    return;
  }
  const Face& f = faces_[index];
  WithMaterial(f.texture.material,
               [&]<Material M>() { ShadeFaceRun<M>(f, hits, rays, n, o, rgb, columns); });
}

}  // namespace autochair::hw::sim
