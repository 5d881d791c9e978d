#include "hw/sim/camera/frame_shader.h"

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

}  // namespace

template <Material M>
void FrameShader::ShadeFaceRun(const Face& f, const RawHit* hits, const PixelRay* rays, int n,
                               const Eigen::Vector3d& o, float* rgb) {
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
                           const Eigen::Vector3d& o, float* rgb) {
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
               [&]<Material M>() { ShadeFaceRun<M>(f, hits, rays, n, o, rgb); });
}

}  // namespace autochair::hw::sim
