#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "hw/sim/camera/cpu_features.h"

#include "hw/sim/camera/ray_caster.h"
#include "hw/sim/camera/ray_geometry.h"
#include "nav/core/camera_model.h"

namespace autochair::hw::sim {

// The per-frame half of the camera's index. All rays of a frame share one origin, so every
// primitive in view is prepared once for that origin (its slab offsets, its quadratic's
// constant) and listed in the 8 x 8 pixel screen tiles its projected bounding box covers,
// nearest first. A pixel then tests only its tile's list and stops at the first primitive that
// starts beyond its best hit. The static grid (PrimitiveGrid) finds the primitives near the
// camera; this finds the ones in each pixel's way.
//
// For the scanline renderer it also keeps each candidate's projected outline (the convex hull
// of its bounding box) and, for boxes, the projection of each face that looks at the camera:
// per row these give the pixels a candidate may cover and the runs where the entered face is
// known, so the exact test runs only along a box's edges.

constexpr int kViewTileShift = 3;
constexpr int kViewTile = 1 << kViewTileShift;

// A primitive prepared for the frame's ray origin o.
struct ViewCandidate {
  enum class Kind : std::uint8_t { kAlignedBox, kRotatedBox, kCylinder };
  Kind kind = Kind::kAlignedBox;
  // Per axis (x, y, z), the slab's two bounds minus the origin: [lower, upper]. Aligned boxes
  // (yaw a multiple of 90 degrees) use world axes, so a slab's t is one multiply by the
  // pixel's inverse direction, and face_map turns world faces (-x +x -y +y) into the box's own
  // face numbers; rotated boxes use their own axes (cos/sin rotate the direction); cylinders
  // use only z.
  double slab[3][2] = {{0, 0}, {0, 0}, {0, 0}};
  double cos_yaw = 1, sin_yaw = 0;
  // Cylinder: the origin relative to the axis (xy), |that|^2 - r^2, and r^2.
  double axis_x = 0, axis_y = 0, outside = 0, r2 = 0;
  std::uint8_t face_map[4] = {0, 1, 2, 3};
  double z_near = 0;  // smallest optical depth of the bounding box: no hit is nearer
  const Primitive* primitive = nullptr;
};

// One pixel's ray: d = R (x', y', 1), so t is optical depth; the inverses are computed once and
// shared by every candidate (a negative one: the ray enters a slab by its upper bound).
struct PixelRay {
  Eigen::Vector3d d;
  double inv[3];
};

namespace view_detail {

// Narrows [t_near, t_far] by a slab (bounds minus origin) along a direction component with
// inverse `inv` (negative: 1 when inv < 0); records the entered face, 2 axis + negative.
inline void Slab(const double bounds[2], double inv, int negative, int axis, double& t_near,
                 double& t_far, int& face) {
  const double enter = bounds[negative] * inv;
  const double leave = bounds[1 - negative] * inv;
  if (enter > t_near) {
    t_near = enter;
    face = 2 * axis + negative;
  }
  t_far = leave < t_far ? leave : t_far;
}

}  // namespace view_detail

// A zero component gives an infinite inverse, which the slabs handle: the ray then lies
// between a slab's planes or misses it (only a ray exactly on a face's plane and parallel to
// it is undecided, and either answer is right for it).
inline PixelRay MakePixelRay(const Eigen::Vector3d& d) {
  const double ix = 1.0 / d.x();
  const double iy = 1.0 / d.y();
  const double iz = 1.0 / d.z();
  return {d, {ix, iy, iz}};
}

#if defined(__x86_64__)
// MakeRowRays' SSE2 loop four pixels at a time; returns where it stopped.
[[gnu::target("avx2")]] inline int MakeRowRaysAvx2(const Eigen::Vector3d& row,
                                                   const double* const column[3], int n,
                                                   PixelRay* out, bool level_z,
                                                   double* const* columns_out) {
  const __m256d one = _mm256_set1_pd(1.0);
  const __m256d rx = _mm256_set1_pd(row.x()), ry = _mm256_set1_pd(row.y());
  const __m256d rz = _mm256_set1_pd(row.z());
  const __m256d row_iz = _mm256_div_pd(one, rz);
  int u = 0;
  for (; u + 4 <= n; u += 4) {
    const __m256d dx = _mm256_add_pd(rx, _mm256_loadu_pd(column[0] + u));
    const __m256d dy = _mm256_add_pd(ry, _mm256_loadu_pd(column[1] + u));
    const __m256d dz = level_z ? rz : _mm256_add_pd(rz, _mm256_loadu_pd(column[2] + u));
    const __m256d ix = _mm256_div_pd(one, dx);
    const __m256d iy = _mm256_div_pd(one, dy);
    const __m256d iz = level_z ? row_iz : _mm256_div_pd(one, dz);
    if (columns_out != nullptr) {
      _mm256_storeu_pd(columns_out[0] + u, dx);
      _mm256_storeu_pd(columns_out[1] + u, dy);
      _mm256_storeu_pd(columns_out[2] + u, dz);
    }
    // Lanes (0, 2) and (1, 3) of the pairs [dx dy], [dz ix], [iy iz].
    const __m256d p0 = _mm256_unpacklo_pd(dx, dy), q0 = _mm256_unpackhi_pd(dx, dy);
    const __m256d p1 = _mm256_unpacklo_pd(dz, ix), q1 = _mm256_unpackhi_pd(dz, ix);
    const __m256d p2 = _mm256_unpacklo_pd(iy, iz), q2 = _mm256_unpackhi_pd(iy, iz);
    auto* a = reinterpret_cast<double*>(&out[u]);
    auto* b = reinterpret_cast<double*>(&out[u + 1]);
    auto* c = reinterpret_cast<double*>(&out[u + 2]);
    auto* d = reinterpret_cast<double*>(&out[u + 3]);
    _mm256_storeu2_m128d(c, a, p0);
    _mm256_storeu2_m128d(c + 2, a + 2, p1);
    _mm256_storeu2_m128d(c + 4, a + 4, p2);
    _mm256_storeu2_m128d(d, b, q0);
    _mm256_storeu2_m128d(d + 2, b + 2, q1);
    _mm256_storeu2_m128d(d + 4, b + 4, q2);
  }
  return u;
}
#endif

// The rays of one image row: out[u] = MakePixelRay(row + (column[0][u], column[1][u],
// column[2][u])), two pixels at a time where SSE2 is there (the same sums and quotients, so the
// same bits).
// With `level` (column[2] all zeros: a camera without roll) and row.z() != 0 every ray of the
// row has d.z = row.z() exactly, so its inverse is one division for the row.
// With `columns_out` (three arrays of n) the directions are also stored as structure of arrays,
// out[u].d(axis) in columns_out[axis][u], for loops that load four or eight at once.
inline void MakeRowRays(const Eigen::Vector3d& row, const double* const column[3], int n,
                        PixelRay* out, bool level = false, double* const* columns_out = nullptr) {
  int u = 0;
#if defined(__SSE2__)
  static_assert(sizeof(PixelRay) == 6 * sizeof(double) && offsetof(PixelRay, inv) == 24,
                "PixelRay is d then inv, six doubles");
#if defined(__x86_64__)
  if (UseAvx2()) u = MakeRowRaysAvx2(row, column, n, out, level && row.z() != 0, columns_out);
#endif
  const __m128d one = _mm_set1_pd(1.0);
  const __m128d rx = _mm_set1_pd(row.x()), ry = _mm_set1_pd(row.y()), rz = _mm_set1_pd(row.z());
  const bool level_z = level && row.z() != 0;
  const __m128d row_iz = _mm_div_pd(one, rz);
  for (; u + 2 <= n; u += 2) {
    const __m128d dx = _mm_add_pd(rx, _mm_loadu_pd(column[0] + u));
    const __m128d dy = _mm_add_pd(ry, _mm_loadu_pd(column[1] + u));
    const __m128d dz = level_z ? rz : _mm_add_pd(rz, _mm_loadu_pd(column[2] + u));
    const __m128d ix = _mm_div_pd(one, dx);
    const __m128d iy = _mm_div_pd(one, dy);
    const __m128d iz = level_z ? row_iz : _mm_div_pd(one, dz);
    if (columns_out != nullptr) {
      _mm_storeu_pd(columns_out[0] + u, dx);
      _mm_storeu_pd(columns_out[1] + u, dy);
      _mm_storeu_pd(columns_out[2] + u, dz);
    }
    // Each ray's six doubles [dx dy dz ix iy iz] in three stores.
    auto* a = reinterpret_cast<double*>(&out[u]);
    auto* b = reinterpret_cast<double*>(&out[u + 1]);
    _mm_storeu_pd(a, _mm_unpacklo_pd(dx, dy));
    _mm_storeu_pd(a + 2, _mm_unpacklo_pd(dz, ix));
    _mm_storeu_pd(a + 4, _mm_unpacklo_pd(iy, iz));
    _mm_storeu_pd(b, _mm_unpackhi_pd(dx, dy));
    _mm_storeu_pd(b + 2, _mm_unpackhi_pd(dz, ix));
    _mm_storeu_pd(b + 4, _mm_unpackhi_pd(iy, iz));
  }
#endif
  for (; u < n; ++u) {
    out[u] = MakePixelRay(row + Eigen::Vector3d(column[0][u], column[1][u], column[2][u]));
    if (columns_out != nullptr) {
      for (int axis = 0; axis < 3; ++axis) columns_out[axis][u] = out[u].d(axis);
    }
  }
}

// Entering hit of a candidate with t in (t_min, t_max); the face is the primitive's own
// numbering (ray_geometry.h).
// Always inlined: it is the inner loop of both first-hit searches, and a call per test costs
// more than the test of an aligned box.
[[gnu::always_inline]] inline bool IntersectCandidate(const ViewCandidate& c, const PixelRay& ray,
                                                      double t_min, double t_max, double* t,
                                                      int* face) {
  using view_detail::Slab;
  if (c.kind == ViewCandidate::Kind::kCylinder) {
    const double dx = ray.d.x();
    const double dy = ray.d.y();
    const double z_lo = c.slab[2][0];
    const double z_hi = c.slab[2][1];
    double best = t_max;
    int best_face = -1;
    const double b = c.axis_x * dx + c.axis_y * dy;
    if (c.outside > 0 && b < 0) {  // outside the circle and moving toward the axis
      const double a = dx * dx + dy * dy;
      const double disc = b * b - a * c.outside;
      if (disc >= 0) {
        const double ts = (-b - std::sqrt(disc)) / a;
        const double z = ts * ray.d.z();
        if (ts > t_min && ts < best && z >= z_lo && z <= z_hi) {
          best = ts;
          best_face = kCylinderSide;
        }
      }
    }
    const bool from_above = z_hi < 0 && ray.d.z() < 0;
    const bool from_below = z_lo > 0 && ray.d.z() > 0;
    if (from_above || from_below) {
      const double tc = (from_above ? z_hi : z_lo) * ray.inv[2];
      if (tc > t_min && tc < best) {
        const double x = c.axis_x + tc * dx;
        const double y = c.axis_y + tc * dy;
        if (x * x + y * y <= c.r2) {
          best = tc;
          best_face = from_above ? kCylinderTop : kCylinderBottom;
        }
      }
    }
    if (best_face < 0) return false;
    *t = best;
    *face = best_face;
    return true;
  }
  double t_near = -1e300;
  double t_far = t_max;
  int f = 0;
  if (c.kind == ViewCandidate::Kind::kAlignedBox) {
    Slab(c.slab[0], ray.inv[0], ray.inv[0] < 0, 0, t_near, t_far, f);
    Slab(c.slab[1], ray.inv[1], ray.inv[1] < 0, 1, t_near, t_far, f);
  } else {
    const double ix = 1.0 / (c.cos_yaw * ray.d.x() + c.sin_yaw * ray.d.y());
    const double iy = 1.0 / (-c.sin_yaw * ray.d.x() + c.cos_yaw * ray.d.y());
    Slab(c.slab[0], ix, ix < 0, 0, t_near, t_far, f);
    Slab(c.slab[1], iy, iy < 0, 1, t_near, t_far, f);
  }
  Slab(c.slab[2], ray.inv[2], ray.inv[2] < 0, 2, t_near, t_far, f);
  if (t_near > t_far || t_near <= t_min || t_near >= t_max) return false;
  *t = t_near;
  *face = (c.kind == ViewCandidate::Kind::kAlignedBox && f < 4) ? c.face_map[f] : f;
  return true;
}

class ViewBins {
 public:
  // Candidates: the static primitives the grid finds within `reach` (m) of the camera, plus
  // every dynamic one, that lie in view before optical depth z_limit.
  // With `hulls`, each candidate also keeps its projected outline and faces, for RowSpan and
  // RowFaceRuns (the scanline renderer).
  ViewBins(const RayCaster& caster, const std::vector<Primitive>& dynamic,
           const Eigen::Isometry3d& world_T_camera, const nav::CameraIntrinsics& intrinsics,
           double z_limit, double reach, bool hulls = false);

  // The candidates of the tile that holds pixel (u, v), nearest first.
  const std::uint32_t* TileBegin(int u, int v) const { return items_.data() + begin_[Tile(u, v)]; }
  const std::uint32_t* TileEnd(int u, int v) const {
    return items_.data() + begin_[Tile(u, v) + 1];
  }
  const ViewCandidate& candidate(std::uint32_t index) const { return candidates_[index]; }
  std::size_t size() const { return candidates_.size(); }

  // Built with hulls: the image rows [first, last] that candidate `index` may cover.
  int RowFirst(std::uint32_t index) const { return hulls_[index].row_first; }
  int RowLast(std::uint32_t index) const { return hulls_[index].row_last; }
  // Built with hulls: the pixels [*u0, *u1] of row v whose rays may meet candidate `index`,
  // with a pixel of margin for rounding (a superset of the pixels whose ray hits it, so the
  // exact test decides); false when none.
  bool RowSpan(std::uint32_t index, int v, int* u0, int* u1) const;

  // A run of pixels of one row whose rays all enter a box through one face, far enough (a
  // hundredth of a pixel) from the face's projected edges that the slab test cannot pick
  // another: there the test's result is known to be bound * (1 / the ray's component along
  // axis) with the box's own face number, the same product the slab test computes.
  struct FaceRun {
    int u0 = 0, u1 = -1;
    int axis = 0;  // 0, 1: the candidate's slab axes (rotated boxes: their own), 2: z
    int face = 0;  // as IntersectCandidate reports it
    double bound = 0;
  };
  // Built with hulls: the face runs of candidate `index` on row v, by increasing u0; returns
  // how many (up to 3; none for cylinders).
  int RowFaceRuns(std::uint32_t index, int v, FaceRun runs[3]) const;

 private:
  // A polygon edge as the row loops want it: x(y) = x0 + (y - y0) slope for y in [y0, y1]
  // (y0 < y1: horizontal edges are left out, their ends belong to the neighbouring edges).
  struct Edge {
    double y0 = 0, y1 = 0, x0 = 0, slope = 0;
  };
  // Appends the non-horizontal edges of the polygon p[0..n) to `out`.
  static void AddEdges(const Eigen::Vector2d* p, int n, std::vector<Edge>* out);

  // A visible face of a box candidate: its projection (a convex polygon, as edges) and what
  // the slab test reports through it.
  struct Face {
    int first = 0;  // edges [first, first + count) of face_edges_
    int count = 0;
    double y_min = 0, y_max = 0;
    int axis = 0;
    int face = 0;
    double bound = 0;
  };
  void AddFaces(const ViewCandidate& c, const Eigen::Matrix3d& camera_R_world,
                const nav::CameraIntrinsics& k);
  // The projected bounding box as a convex polygon in image coordinates (counter-clockwise),
  // points [first, first + count) of hull_points_.
  struct Hull {
    int first = 0;
    int count = 0;
    int row_first = 0;
    int row_last = -1;
    int face_first = 0;  // into faces_
    int face_count = 0;
    int edge_first = 0;  // into hull_edges_
    int edge_count = 0;
  };

  std::size_t Tile(int u, int v) const {
    return static_cast<std::size_t>(v >> kViewTileShift) * tiles_x_ +
           static_cast<std::size_t>(u >> kViewTileShift);
  }

  int tiles_x_ = 0;
  int tiles_y_ = 0;
  std::vector<ViewCandidate> candidates_;  // sorted by z_near
  std::vector<std::uint32_t> begin_;       // per tile, offsets into items_ (plus one)
  std::vector<std::uint32_t> items_;       // indices into candidates_
  std::vector<Hull> hulls_;                // per candidate, when built with hulls
  std::vector<Eigen::Vector2d> hull_points_;
  std::vector<Face> faces_;
  std::vector<Edge> hull_edges_;
  std::vector<Edge> face_edges_;
  double last_column_ = 0;  // width - 1
};

}  // namespace autochair::hw::sim
