#include "hw/sim/camera/depth_camera.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "hw/sim/camera/cpu_features.h"
#include "hw/sim/camera/depth_rows.h"
#include "hw/sim/camera/frame_shader.h"
#include "hw/sim/camera/pixel_random.h"
#include "hw/sim/camera/sensor_model.h"
#include "hw/sim/camera/surface_texture.h"
#include "hw/sim/camera/view_bins.h"

namespace autochair::hw::sim {
namespace {

// Glass panes a ray may see through before the rest is ignored.
constexpr int kMaxGlassLayers = 4;

// The depth pipeline looks this far beyond max_range, so that flying pixels at the range
// limit mix with a background slightly out of range, and not with nothing.
constexpr double kDepthBeyondRange = 1.0;  // m

// hits[0, n) = h, two hits (48 bytes) per three 16-byte stores: std::fill copies a 24-byte
// struct field by field, reloading it each time.
void FillHits(const RawHit& h, RawHit* hits, int n) {
  int u = 0;
#if defined(__SSE2__)
  alignas(16) unsigned char pair[2 * sizeof(RawHit)];
  std::memcpy(pair, &h, sizeof(RawHit));
  std::memcpy(pair + sizeof(RawHit), &h, sizeof(RawHit));
  const __m128i a = _mm_load_si128(reinterpret_cast<const __m128i*>(pair));
  const __m128i b = _mm_load_si128(reinterpret_cast<const __m128i*>(pair + 16));
  const __m128i c = _mm_load_si128(reinterpret_cast<const __m128i*>(pair + 32));
  for (; u + 2 <= n; u += 2) {
    auto* out = reinterpret_cast<unsigned char*>(hits + u);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out), a);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + 16), b);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + 32), c);
  }
#endif
  for (; u < n; ++u) hits[u] = h;
}

// Where Render stores, for each pixel of a run of opaque hits, the depth as a double (row_t),
// the label and true depth up to max_range and the sensed and returned depths up to depth_limit
// (else kNothing and zeros); each pointer at the run's first pixel.
struct RunOutput {
  double* row_t;
  HitClass* labels;
  float* true_depth;
  float* sensed;
  float* returned;
};
static_assert(sizeof(HitClass) == 1 && static_cast<int>(HitClass::kNothing) == 0);
#if defined(__x86_64__)
// Four 64-bit lane masks as four 32-bit ones.
[[gnu::target("avx2")]] inline __m128 NarrowMask(__m256d mask) {
  return _mm256_castps256_ps128(
      _mm256_permutevar8x32_ps(_mm256_castpd_ps(mask), _mm256_setr_epi32(0, 2, 4, 6, 1, 3, 5, 7)));
}

// Render's per-run store loop for hits[0, n) of class `hit_class`, four pixels at a time: the
// same comparisons and conversions (round to nearest), as masks. Returns where it stopped; the
// caller's scalar loop does the rest.
[[gnu::target("avx2")]] int StoreRunAvx2(const RawHit* hits, int n, HitClass hit_class,
                                         double max_range, double depth_limit,
                                         const RunOutput& out) {
  const __m256d in_range_limit = _mm256_set1_pd(max_range);
  const __m256d sensed_limit = _mm256_set1_pd(depth_limit);
  const __m128i label = _mm_set1_epi8(static_cast<char>(hit_class));
  int p = 0;
  for (; p + 4 <= n; p += 4) {
    const __m256d t = _mm256_set_pd(hits[p + 3].t, hits[p + 2].t, hits[p + 1].t, hits[p].t);
    _mm256_storeu_pd(out.row_t + p, t);
    const __m128 tf = _mm256_cvtpd_ps(t);
    const __m128 in_range = NarrowMask(_mm256_cmp_pd(t, in_range_limit, _CMP_LE_OQ));
    const __m128 sensed = _mm_and_ps(NarrowMask(_mm256_cmp_pd(t, sensed_limit, _CMP_LE_OQ)), tf);
    _mm_storeu_ps(out.true_depth + p, _mm_and_ps(in_range, tf));
    _mm_storeu_ps(out.sensed + p, sensed);
    _mm_storeu_ps(out.returned + p, sensed);
    // The four lane masks as four bytes (0 or 0xff), then the label where set (kNothing is 0).
    const __m128i m = _mm_castps_si128(in_range);
    const __m128i bytes = _mm_and_si128(_mm_packs_epi16(_mm_packs_epi32(m, m), m), label);
    const int labels4 = _mm_cvtsi128_si32(bytes);
    std::memcpy(out.labels + p, &labels4, 4);
  }
  return p;
}
#endif

HitClass ClassOf(const RawHit& h) {
  if (h.primitive != nullptr) return h.primitive->hit_class;
  return h.part == FloorHit::Part::kHoleSide ? HitClass::kHoleSide : HitClass::kFloor;
}

Material MaterialOf(const RawHit& h, Material floor_material) {
  return h.primitive != nullptr ? h.primitive->material : floor_material;
}

// Do two hits lie on one surface (primitive and face, or the same floor part)? The fields that
// say so fill bytes [8, 24) of a RawHit without padding, so two 8-byte compares decide it.
static_assert(offsetof(RawHit, primitive) == 8 && offsetof(RawHit, face) == 16 &&
              offsetof(RawHit, hole) == 20 && offsetof(RawHit, part) == 22 &&
              offsetof(RawHit, valid) == 23 && sizeof(RawHit) == 24);
bool SameSurface(const RawHit& a, const RawHit& b) {
  std::uint64_t ka[2];
  std::uint64_t kb[2];
  std::memcpy(ka, &a.primitive, sizeof ka);
  std::memcpy(kb, &b.primitive, sizeof kb);
  return ka[0] == kb[0] && ka[1] == kb[1];
}

// The moving cylinders as primitives, numbered after the static ones (FrameShader keys on it).
std::vector<Primitive> ToPrimitives(const std::vector<SolidCylinder>& cylinders, int first_index) {
  std::vector<Primitive> out;
  out.reserve(cylinders.size());
  for (const SolidCylinder& c : cylinders) {
    out.push_back(Primitive::FromCylinder(c));
    out.back().index = first_index + static_cast<int>(out.size()) - 1;
  }
  return out;
}

bool InAnyHoleBounds(const std::vector<PreparedHole>& holes, double x, double y) {
  for (const PreparedHole& h : holes) {
    if (x >= h.min.x() && x <= h.max.x() && y >= h.min.y() && y <= h.max.y()) return true;
  }
  return false;
}

// One frame's ray caster: the floor analytically, the primitives from the view bins.
class FrameCaster {
 public:
  FrameCaster(const ViewBins& bins, const std::vector<PreparedHole>& holes,
              const Eigen::Vector3d& origin, double t_limit)
      : bins_(bins), holes_(holes), o_(origin), t_limit_(t_limit) {}

  // The floor's hit beyond t_min along the pixel's ray, if nearer than the cast limit; the
  // start of every first-hit search.
  RawHit Floor(const PixelRay& ray, double t_min) const {
    RawHit best;
    best.t = t_limit_;
    if (ray.d.z() < 0) {
      const double tf = -o_.z() * ray.inv[2];
      if (tf < best.t) {
        const double x = o_.x() + tf * ray.d.x();
        const double y = o_.y() + tf * ray.d.y();
        if (!holes_.empty() && InAnyHoleBounds(holes_, x, y)) {
          CastFloor(holes_, o_, ray.d, t_min, &best);
        } else if (tf > t_min) {
          best.SetFloor(FloorHit{tf, FloorHit::Part::kFloor, -1, -1});
        }
      }
    }
    return best;
  }

  // Narrows *best by candidate `index` (which must come after every candidate already tested
  // on this ray, in the bins' nearest-first order).
  void Test(std::uint32_t index, const PixelRay& ray, double t_min, RawHit* best) const {
    const ViewCandidate& c = bins_.candidate(index);
    double t = 0;
    int face = 0;
    if (c.z_near < best->t && IntersectCandidate(c, ray, t_min, best->t, &t, &face)) {
      best->SetPrimitive(t, c.primitive, face);
    }
  }

  // The first entering hit beyond t_min along the pixel's ray among the floor and the tile's
  // candidates [first, last), nearest first; a candidate whose bounding box starts beyond the
  // best hit ends the search.
  RawHit Cast(const PixelRay& ray, double t_min, const std::uint32_t* first,
              const std::uint32_t* last) const {
    RawHit best = Floor(ray, t_min);
    for (const std::uint32_t* it = first; it != last; ++it) {
      const ViewCandidate& c = bins_.candidate(*it);
      if (c.z_near >= best.t) break;
      double t = 0;
      int face = 0;
      if (IntersectCandidate(c, ray, t_min, best.t, &t, &face)) {
        best.SetPrimitive(t, c.primitive, face);
      }
    }
    return best;
  }

  // Row v's first hits (t_min = 0) in scanline order: the floor for every pixel, then each
  // candidate over its projected span of the row, nearest first, with the same exact test and
  // strict "nearer than" as Cast. A candidate outside its span cannot be hit, and skipping one
  // that starts beyond a pixel's best hit is what Cast's early exit does, so every pixel gets
  // the bytes Cast would give it. `active` lists the candidates that may cover row v, in
  // order.
  // With `level_row` every ray of the row has the same z component (a camera without roll), so
  // away from holes the floor's hit is one depth for the whole row.
  void CastRow(int v, const std::vector<std::uint32_t>& active, const PixelRay* rays, RawHit* hits,
               int width, bool level_row) const {
    // Floor(ray, 0) for the row, with the two common outcomes copied whole rather than built
    // field by field per pixel.
    RawHit miss;
    miss.t = t_limit_;
    RawHit floor;
    floor.SetFloor(FloorHit{0.0, FloorHit::Part::kFloor, -1, -1});
    if (level_row) {
      // Floor()'s arithmetic once: the same inverse, so the same depth as every pixel's.
      const PixelRay& ray = rays[0];
      const double tf = -o_.z() * ray.inv[2];
      const bool reaches = ray.d.z() < 0 && tf < t_limit_;
      RawHit row_hit = miss;
      if (reaches && tf > 0.0) {
        row_hit = floor;
        row_hit.t = tf;
      }
      FillHits(row_hit, hits, width);
      // Only the pixels whose floor point lies in a hole's bounds take the hole's path.
      if (reaches && !holes_.empty()) {
        for (int u = 0; u < width; ++u) {
          const double x = o_.x() + tf * rays[u].d.x();
          const double y = o_.y() + tf * rays[u].d.y();
          if (InAnyHoleBounds(holes_, x, y)) {
            hits[u] = miss;
            CastFloor(holes_, o_, rays[u].d, 0.0, &hits[u]);
          }
        }
      }
    } else {
      CastFloorRow(rays, hits, width, miss, floor);
    }
    CastCandidates(v, active, rays, hits);
  }

  // Floor(ray, 0) for each pixel of a row.
  void CastFloorRow(const PixelRay* rays, RawHit* hits, int width, const RawHit& miss,
                    const RawHit& floor) const {
    for (int u = 0; u < width; ++u) {
      const PixelRay& ray = rays[u];
      RawHit& hit = hits[u];
      hit = miss;
      if (!(ray.d.z() < 0)) continue;
      const double tf = -o_.z() * ray.inv[2];
      if (!(tf < t_limit_)) continue;
      const double x = o_.x() + tf * ray.d.x();
      const double y = o_.y() + tf * ray.d.y();
      if (!holes_.empty() && InAnyHoleBounds(holes_, x, y)) {
        CastFloor(holes_, o_, ray.d, 0.0, &hit);
      } else if (tf > 0.0) {
        hit = floor;
        hit.t = tf;
      }
    }
  }

  // The candidates' part of CastRow.
  void CastCandidates(int v, const std::vector<std::uint32_t>& active, const PixelRay* rays,
                      RawHit* hits) const {
    for (const std::uint32_t index : active) {
      int u0 = 0;
      int u1 = -1;
      if (!bins_.RowSpan(index, v, &u0, &u1)) continue;
      // Every test of this candidate starts with "z_near < best": the pixels at either end of
      // the span that fail it (hidden behind nearer solids on this row) cannot change, so the
      // span shrinks to the pixels between; with none left the candidate is skipped.
      const double z_near = bins_.candidate(index).z_near;
      while (u0 <= u1 && !(z_near < hits[u0].t)) ++u0;
      if (u0 > u1) continue;
      while (!(z_near < hits[u1].t)) --u1;
      // Inside a face's run the slab test's answer is known, so only its depth is computed;
      // the pixels around the runs (the box's edges) take the full test.
      ViewBins::FaceRun runs[3];
      const int n_runs = bins_.RowFaceRuns(index, v, runs);
      int u = u0;
      for (int r = 0; r < n_runs; ++r) {
        const int run_end = std::min(runs[r].u1, u1);
        for (const int run_start = std::min(std::max(runs[r].u0, u), u1 + 1); u < run_start; ++u) {
          Test(index, rays[u], 0.0, &hits[u]);
        }
        TestFace(index, runs[r], rays, hits, u, run_end);
        u = std::max(u, run_end + 1);
      }
      for (; u <= u1; ++u) Test(index, rays[u], 0.0, &hits[u]);
    }
  }

  // Test() for the pixels [u0, u1] of a face run: the entering depth is the face's bound times
  // the ray's inverse component, computed as IntersectCandidate computes it, so the bytes are
  // the same; the depth test (after the candidate's z_near, as in Test) is all that is left.
  void TestFace(std::uint32_t index, const ViewBins::FaceRun& run, const PixelRay* rays,
                RawHit* hits, int u0, int u1) const {
    const ViewCandidate& c = bins_.candidate(index);
    // Locals: the stores into hits[] may alias the candidate and the run as far as the compiler
    // knows, which would reload them for every pixel.
    const double z_near = c.z_near;
    const Primitive* const primitive = c.primitive;
    const std::int32_t face = run.face;
    const double bound = run.bound;
    auto narrow = [&](RawHit& best, double t) {
      const double best_t = best.t;
      if (z_near < best_t && t < best_t) best.SetPrimitive(t, primitive, face);
    };
    if (c.kind == ViewCandidate::Kind::kRotatedBox && run.axis < 2) {
      const double cos_yaw = c.cos_yaw;
      const double sin_yaw = c.sin_yaw;
      for (int u = u0; u <= u1; ++u) {
        const Eigen::Vector3d& d = rays[u].d;
        const double inv = run.axis == 0 ? 1.0 / (cos_yaw * d.x() + sin_yaw * d.y())
                                         : 1.0 / (-sin_yaw * d.x() + cos_yaw * d.y());
        narrow(hits[u], bound * inv);
      }
      return;
    }
    const int axis = run.axis;
    for (int u = u0; u <= u1; ++u) narrow(hits[u], bound * rays[u].inv[axis]);
  }

 private:
  const ViewBins& bins_;
  const std::vector<PreparedHole>& holes_;
  Eigen::Vector3d o_;
  double t_limit_;
};

}  // namespace

nav::Status DepthCameraOptions::Validate() const {
  if (nav::Status s = intrinsics.Validate(); !s.ok()) return s;
  if (renderer != "raster" && renderer != "raycast") {
    return nav::Status::Error("invalid_config", "renderer is neither raster nor raycast");
  }
  if (rgb_max_depth_m < intrinsics.max_range) {
    return nav::Status::Error("invalid_config", "rgb_max_depth_m < intrinsics.max_range");
  }
  return nav::Status::Ok();
}

DepthCamera::DepthCamera(const Scene& scene, DepthCameraOptions options)
    : options_(std::move(options)),
      caster_(scene, options_.grid_cell_m),
      base_T_camera_(options_.mount.base_T_camera()) {
  const nav::CameraIntrinsics& k = options_.intrinsics;
  ray_x_.resize(k.width);
  ray_y_.resize(k.height);
  for (int u = 0; u < k.width; ++u) ray_x_[u] = (u - k.cx) / k.fx;
  for (int v = 0; v < k.height; ++v) ray_y_[v] = (v - k.cy) / k.fy;
  const double x = std::max(std::abs(ray_x_.front()), std::abs(ray_x_.back()));
  const double y = std::max(std::abs(ray_y_.front()), std::abs(ray_y_.back()));
  max_ray_norm_ = std::sqrt(x * x + y * y + 1.0);
}

Eigen::Isometry3d DepthCamera::WorldTCamera(const nav::Pose2& world_T_base) const {
  Eigen::Isometry3d world_T_base3 = Eigen::Isometry3d::Identity();
  world_T_base3.linear() =
      Eigen::AngleAxisd(world_T_base.yaw(), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  world_T_base3.translation() = Eigen::Vector3d(world_T_base.x(), world_T_base.y(), 0.0);
  return world_T_base3 * base_T_camera_;
}

std::optional<RayHit> DepthCamera::CastRay(const Eigen::Vector3d& origin,
                                           const Eigen::Vector3d& dir, double max_distance,
                                           const std::vector<SolidCylinder>& dynamic) const {
  const double norm = dir.norm();
  if (!(norm > 0)) return std::nullopt;
  const Eigen::Vector3d d = dir / norm;
  const std::vector<Primitive> moving =
      ToPrimitives(dynamic, static_cast<int>(caster_.primitives().size()));
  const RawHit h = caster_.Cast(origin, d, 0.0, max_distance, moving);
  if (!h.valid) return std::nullopt;
  const SurfacePoint s = caster_.Describe(h, origin, d);
  return RayHit{h.t, s.point, s.normal, s.hit_class, s.material, s.surface_id};
}

SimCameraFrame DepthCamera::Render(const nav::Pose2& world_T_base,
                                   const std::vector<SolidCylinder>& dynamic, nav::Time stamp,
                                   std::uint64_t seed, std::uint64_t sequence) const {
  const nav::CameraIntrinsics& k = options_.intrinsics;
  const int width = k.width;
  const int height = k.height;
  const std::size_t n = static_cast<std::size_t>(width) * height;
  const bool rgb = options_.render_rgb;
  const bool effects = options_.material_effects;

  SimCameraFrame out;
  out.frame.stamp = stamp;
  out.frame.sequence = sequence;
  out.frame.intrinsics = k;
  out.frame.depth_mm.assign(n, 0);
  if (rgb) out.frame.rgb.resize(3 * n);
  out.labels.assign(n, HitClass::kNothing);
  out.true_depth_m.assign(n, 0.0f);

  // Optical depth up to which the depth pipeline and the colour image look. The depth output
  // is the same with or without colour: only the colour looks farther.
  const double depth_limit = k.max_range + kDepthBeyondRange;
  const double cast_limit = rgb ? std::max(options_.rgb_max_depth_m, depth_limit) : depth_limit;

  const Eigen::Isometry3d world_T_camera = WorldTCamera(world_T_base);
  const Eigen::Vector3d o = world_T_camera.translation();
  const Eigen::Matrix3d R = world_T_camera.linear();
  const Eigen::Vector3d axis_x = R.col(0);
  const std::vector<Primitive> moving =
      ToPrimitives(dynamic, static_cast<int>(caster_.primitives().size()));
  const bool raster = options_.renderer == "raster";
  const ViewBins bins(caster_, moving, world_T_camera, k, cast_limit, cast_limit * max_ray_norm_,
                      raster);
  const FrameCaster caster(bins, caster_.holes(), o, cast_limit);
  const Material floor_material = caster_.floor_material();
  const PixelRandom rng(seed, sequence);

  // Pass 2 (flying pixels, noise, range, mm) runs one row behind this pass.
  DepthRows::Model row_model;
  row_model.width = width;
  row_model.height = height;
  row_model.min_range = k.min_range;
  row_model.max_range = k.max_range;
  row_model.noise = options_.noise;
  row_model.flying_pixels = options_.flying_pixels;
  row_model.flying = {options_.flying_pixel_min_jump_m, options_.flying_pixel_probability};
  DepthRows depth_rows(row_model, rng, out.frame.depth_mm.data());

  std::array<RawHit, kMaxGlassLayers> panes;  // scratch of the glass pixels
  FrameShader shader(caster_, moving);        // the opaque surfaces
  TextureCache textures;                      // the opaque surfaces behind glass
  TextureCache glass_textures;                // of the panes in front of them
  // One row's rays and first hits, the candidates that may cover it (scanline path), and its
  // colours as floats (converted to bytes once per row).
  std::vector<PixelRay> row_rays(static_cast<std::size_t>(width));
  std::vector<RawHit> row_hits(static_cast<std::size_t>(width));
  std::vector<float> row_rgb(rgb ? 3 * static_cast<std::size_t>(width) : 0);
  // The row's hit depths and ray directions again as structure of arrays, for the shader's wide
  // loads (per pixel they hold row_hits[u].t and row_rays[u].d).
  std::vector<double> row_t(static_cast<std::size_t>(width));
  std::vector<double> row_d(3 * static_cast<std::size_t>(width));
  double* const row_d_out[3] = {row_d.data(), row_d.data() + width, row_d.data() + 2 * width};
  std::vector<std::uint32_t> active;
  // Per column, x' times the camera's x axis in the world: a pixel's ray is its row's ray plus
  // this (the products of row + x' axis_x, computed once per frame instead of once per row).
  std::vector<double> columns(3 * static_cast<std::size_t>(width));
  for (int axis = 0; axis < 3; ++axis) {
    for (int u = 0; u < width; ++u) columns[axis * width + u] = ray_x_[u] * axis_x(axis);
  }
  const double* const column[3] = {columns.data(), columns.data() + width,
                                   columns.data() + 2 * width};
  const Color background = BackgroundColor();
  // A camera without roll: x' moves a ray only horizontally, so a row's rays share their z.
  const bool level_rows =
      std::all_of(column[2], column[2] + width, [](double c) { return c == 0; });

  // A glass pixel: the depth stops at the first pane that reflects (5%), the colour shows what
  // lies behind all of them, tinted by each. Rare, so it keeps a path of its own.
  auto glass_pixel = [&](int u, int v, float* s_row, float* r_row) {
    const std::size_t i = static_cast<std::size_t>(v) * width + u;
    const PixelRay& ray = row_rays[u];
    RawHit hit = row_hits[u];
    RawHit depth_hit = hit;
    int n_panes = 0;
    bool depth_found = false;
    while (hit.valid && MaterialOf(hit, floor_material) == Material::kGlass &&
           n_panes < kMaxGlassLayers) {
      if (!depth_found) {
        const std::uint32_t stream = static_cast<std::uint32_t>(PixelStream::kGlass) + n_panes;
        if (!effects || !GlassPassesThrough(rng.Bits(static_cast<std::uint32_t>(i), stream))) {
          depth_hit = hit;
          depth_found = true;
          if (!rgb) break;
        }
      }
      panes[n_panes++] = hit;
      hit = caster.Cast(ray, hit.t, bins.TileBegin(u, v), bins.TileEnd(u, v));
    }
    if (!depth_found) depth_hit = hit;
    if (depth_hit.valid && depth_hit.t <= depth_limit) {
      s_row[u] = static_cast<float>(depth_hit.t);
      double z = depth_hit.t;
      const Material m = MaterialOf(depth_hit, floor_material);
      if (effects && (m == Material::kMetal || m == Material::kBlack)) {
        const double norm = ray.d.norm();  // range = t |d|
        const MaterialReturn r = MaterialEffect(
            m, z * norm, rng.Bits(static_cast<std::uint32_t>(i), PixelStream::kMaterial));
        z = r.returned ? z + r.extra_range_m / norm : 0.0;
      }
      r_row[u] = static_cast<float>(z);
    }
    if (rgb) {
      Color color =
          hit.valid ? ShadeOpaque(caster_.Describe(hit, o, ray.d), ray.d, textures) : background;
      for (int p = n_panes - 1; p >= 0; --p) {
        color = ThroughGlass(caster_.Describe(panes[p], o, ray.d), ray.d, color, glass_textures);
      }
      float* out_rgb = row_rgb.data() + 3 * static_cast<std::size_t>(u);
      out_rgb[0] = color.r;
      out_rgb[1] = color.g;
      out_rgb[2] = color.b;
    }
  };

  for (int v = 0; v < height; ++v) {
    const Eigen::Vector3d row = R.col(2) + ray_y_[v] * R.col(1);
    float* s_row = depth_rows.StartSensed(v);
    float* r_row = depth_rows.StartReturned(v);
    MakeRowRays(row, column, width, row_rays.data(), level_rows, row_d_out);
    if (raster) {
      active.clear();
      for (std::uint32_t c = 0; c < bins.size(); ++c) {
        if (bins.RowFirst(c) <= v && v <= bins.RowLast(c)) active.push_back(c);
      }
      caster.CastRow(v, active, row_rays.data(), row_hits.data(), width, level_rows);
    } else {
      for (int u = 0; u < width; ++u) {
        row_hits[u] = caster.Cast(row_rays[u], 0.0, bins.TileBegin(u, v), bins.TileEnd(u, v));
      }
    }
    const std::size_t row_start = static_cast<std::size_t>(v) * width;
    HitClass* labels = out.labels.data() + row_start;
    float* true_depth = out.true_depth_m.data() + row_start;
    // The row in runs of pixels that hit one surface: class, material and shading are the
    // run's, only depths and random draws are per pixel.
    for (int u = 0; u < width;) {
      const RawHit& first = row_hits[u];
      int end = u + 1;
      while (end < width && SameSurface(row_hits[end], first)) ++end;
      if (!first.valid) {
        if (rgb) {
          for (int p = u; p < end; ++p) {
            row_rgb[3 * p] = background.r;
            row_rgb[3 * p + 1] = background.g;
            row_rgb[3 * p + 2] = background.b;
          }
        }
        u = end;
        continue;
      }
      const HitClass hit_class = ClassOf(first);
      const Material m = MaterialOf(first, floor_material);
      // The first hit is the ground truth, glass or not.
      if (m == Material::kGlass) {
        for (int p = u; p < end; ++p) {
          if (row_hits[p].t <= k.max_range) {
            labels[p] = hit_class;
            true_depth[p] = static_cast<float>(row_hits[p].t);
          }
        }
        for (int p = u; p < end; ++p) glass_pixel(p, v, s_row, r_row);
        u = end;
        continue;
      }
      // Every pixel belongs to one run, so storing the untouched values (kNothing, 0) where
      // the hit is out of range is what leaving them would give, without a branch.
      int p = u;
#if defined(__x86_64__)
      if (UseAvx2()) {
        const RunOutput run_out{row_t.data() + u, labels + u, true_depth + u, s_row + u, r_row + u};
        p += StoreRunAvx2(&row_hits[u], end - u, hit_class, k.max_range, depth_limit, run_out);
      }
#endif
      for (; p < end; ++p) {
        const double t = row_hits[p].t;
        row_t[p] = t;
        const auto tf = static_cast<float>(t);
        const bool in_range = t <= k.max_range;
        labels[p] = in_range ? hit_class : HitClass::kNothing;
        true_depth[p] = in_range ? tf : 0.0f;
        const float sensed = t <= depth_limit ? tf : 0.0f;
        s_row[p] = sensed;
        r_row[p] = sensed;
      }
      if (effects && (m == Material::kMetal || m == Material::kBlack)) {
        for (int p = u; p < end; ++p) {
          if (!(row_hits[p].t <= depth_limit)) continue;
          const double z = row_hits[p].t;
          const double norm = row_rays[p].d.norm();  // range = t |d|
          const MaterialReturn r = MaterialEffect(
              m, z * norm,
              rng.Bits(static_cast<std::uint32_t>(row_start + p), PixelStream::kMaterial));
          r_row[p] = static_cast<float>(r.returned ? z + r.extra_range_m / norm : 0.0);
        }
      }
      if (rgb) {
        FrameShader::RunColumns columns;
        columns.t = row_t.data() + u;
        for (int axis = 0; axis < 3; ++axis) columns.d[axis] = row_d_out[axis] + u;
        shader.ShadeRun(&row_hits[u], &row_rays[u], end - u, o, &row_rgb[3 * u], &columns);
      }
      u = end;
    }
    if (rgb) StoreRgbRow(row_rgb.data(), width, out.frame.rgb.data() + 3 * row_start);
    if (v > 0) depth_rows.Finish(v - 1);
  }
  depth_rows.Finish(height - 1);
  return out;
}

}  // namespace autochair::hw::sim
