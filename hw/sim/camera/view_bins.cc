#include "hw/sim/camera/view_bins.h"

#include <algorithm>
#include <cmath>

namespace autochair::hw::sim {
namespace {

#if defined(__SSE2__)
// mask ? a : b, lane by lane (mask lanes all ones or all zeros).
inline __m128d Select(__m128d mask, __m128d a, __m128d b) {
  return _mm_or_pd(_mm_and_pd(mask, a), _mm_andnot_pd(mask, b));
}

// Narrows [*mins, *maxs] lane by lane by the x of each edge e[0, n) on the line y of that lane,
// where the edge spans it: x(y) = x0 + (y - y0) slope, as the scalar loops compute it.
template <class Edge>
void NarrowByEdges(const Edge* e, int n, __m128d y, __m128d* mins, __m128d* maxs) {
  const __m128d big = _mm_set1_pd(1e300), small = _mm_set1_pd(-1e300);
  for (int i = 0; i < n; ++i) {
    const __m128d y0 = _mm_set1_pd(e[i].y0);
    const __m128d in = _mm_and_pd(_mm_cmpge_pd(y, y0), _mm_cmple_pd(y, _mm_set1_pd(e[i].y1)));
    const __m128d x =
        _mm_add_pd(_mm_set1_pd(e[i].x0), _mm_mul_pd(_mm_sub_pd(y, y0), _mm_set1_pd(e[i].slope)));
    *mins = _mm_min_pd(*mins, Select(in, x, big));
    *maxs = _mm_max_pd(*maxs, Select(in, x, small));
  }
}
#endif

// Corners closer to the camera plane than this are clipped before projection, m.
constexpr double kNearClip = 1e-4;

// The pixel rectangle [u0, u1] x [v0, v1] that the primitive's bounding box can cover, and
// its smallest optical depth; false when it is out of view or starts beyond z_limit. With
// `points`, appends the projected points whose convex hull is the clipped box's projection.
bool ProjectBounds(const Primitive& p, const Eigen::Matrix3d& camera_R_world,
                   const Eigen::Vector3d& camera_in_world, const nav::CameraIntrinsics& k,
                   double z_limit, double* z_near, int rect[4],
                   std::vector<Eigen::Vector2d>* points) {
  Eigen::Vector3d c[8];
  double z_min = 1e300;
  double z_max = -1e300;
  for (int i = 0; i < 8; ++i) {
    c[i] = camera_R_world * (p.BoundCorner(i) - camera_in_world);
    z_min = std::min(z_min, c[i].z());
    z_max = std::max(z_max, c[i].z());
  }
  if (z_max <= kNearClip || z_min >= z_limit) return false;
  *z_near = std::max(z_min, 0.0);
  double u_min = 1e300, u_max = -1e300, v_min = 1e300, v_max = -1e300;
  auto add = [&](const Eigen::Vector3d& q) {
    const double u = k.fx * q.x() / q.z() + k.cx;
    const double v = k.fy * q.y() / q.z() + k.cy;
    u_min = std::min(u_min, u);
    u_max = std::max(u_max, u);
    v_min = std::min(v_min, v);
    v_max = std::max(v_max, v);
    if (points != nullptr) points->emplace_back(u, v);
  };
  for (int i = 0; i < 8; ++i) {
    if (c[i].z() > kNearClip) add(c[i]);
  }
  if (z_min <= kNearClip) {
    // The box crosses the camera plane: its visible part is the box clipped to z > kNearClip,
    // whose projection is spanned by the corners in front and the edges' crossings.
    for (int i = 0; i < 8; ++i) {
      for (int bit = 1; bit < 8; bit <<= 1) {
        if (i & bit) continue;
        const Eigen::Vector3d& a = c[i];
        const Eigen::Vector3d& b = c[i | bit];
        if ((a.z() > kNearClip) == (b.z() > kNearClip)) continue;
        const double s = (kNearClip - a.z()) / (b.z() - a.z());
        Eigen::Vector3d q = a + s * (b - a);
        q.z() = kNearClip;
        add(q);
      }
    }
  }
  // One pixel of margin for rounding; pixel u's ray passes through image coordinate u.
  const double w = k.width - 1;
  const double h = k.height - 1;
  if (u_max < -1 || v_max < -1 || u_min > w + 1 || v_min > h + 1) return false;
  rect[0] = static_cast<int>(std::clamp(std::floor(u_min) - 1, 0.0, w));
  rect[1] = static_cast<int>(std::clamp(std::ceil(u_max) + 1, 0.0, w));
  rect[2] = static_cast<int>(std::clamp(std::floor(v_min) - 1, 0.0, h));
  rect[3] = static_cast<int>(std::clamp(std::ceil(v_max) + 1, 0.0, h));
  return true;
}

// Replaces points [first, end) by their convex hull, counter-clockwise (Andrew's monotone
// chain); returns the hull's size. At most 20 points, so sorting them costs nothing.
int ConvexHullInPlace(std::vector<Eigen::Vector2d>* points, std::size_t first) {
  std::vector<Eigen::Vector2d> in(points->begin() + static_cast<std::ptrdiff_t>(first),
                                  points->end());
  std::sort(in.begin(), in.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  points->resize(first);
  if (in.size() < 3) {
    points->insert(points->end(), in.begin(), in.end());
    return static_cast<int>(in.size());
  }
  std::vector<Eigen::Vector2d> h(2 * in.size());
  std::size_t n = 0;
  for (const Eigen::Vector2d& q : in) {  // lower chain
    while (n >= 2 && cross(h[n - 2], h[n - 1], q) <= 0) --n;
    h[n++] = q;
  }
  const std::size_t lower = n + 1;
  for (std::size_t i = in.size() - 1; i-- > 0;) {  // upper chain
    while (n >= lower && cross(h[n - 2], h[n - 1], in[i]) <= 0) --n;
    h[n++] = in[i];
  }
  --n;  // the last point repeats the first
  points->insert(points->end(), h.begin(), h.begin() + static_cast<std::ptrdiff_t>(n));
  return static_cast<int>(n);
}

// The candidate form of a primitive for rays from o.
ViewCandidate Prepare(const Primitive& p, const Eigen::Vector3d& o) {
  ViewCandidate c;
  c.primitive = &p;
  c.slab[2][0] = p.z0 - o.z();
  c.slab[2][1] = p.z1 - o.z();
  if (p.kind == Primitive::Kind::kCylinder) {
    c.kind = ViewCandidate::Kind::kCylinder;
    c.axis_x = o.x() - p.cx;
    c.axis_y = o.y() - p.cy;
    c.r2 = p.hx * p.hx;
    c.outside = c.axis_x * c.axis_x + c.axis_y * c.axis_y - c.r2;
    return c;
  }
  constexpr double kAxisTolerance = 1e-9;
  const bool along_x = std::abs(p.sin_yaw) < kAxisTolerance;
  const bool along_y = std::abs(p.cos_yaw) < kAxisTolerance;
  if (along_x || along_y) {
    c.kind = ViewCandidate::Kind::kAlignedBox;
    const Eigen::Vector2d lo = p.FootprintMin();
    const Eigen::Vector2d hi = p.FootprintMax();
    c.slab[0][0] = lo.x() - o.x();
    c.slab[0][1] = hi.x() - o.x();
    c.slab[1][0] = lo.y() - o.y();
    c.slab[1][1] = hi.y() - o.y();
    // World faces -x +x -y +y as the box's own faces (see FaceNormal).
    static constexpr std::uint8_t kMaps[4][4] = {
        {0, 1, 2, 3},  // yaw 0
        {1, 0, 3, 2},  // yaw pi
        {3, 2, 0, 1},  // yaw +pi/2
        {2, 3, 1, 0},  // yaw -pi/2
    };
    const int m = along_x ? (p.cos_yaw > 0 ? 0 : 1) : (p.sin_yaw > 0 ? 2 : 3);
    std::copy(kMaps[m], kMaps[m] + 4, c.face_map);
    return c;
  }
  c.kind = ViewCandidate::Kind::kRotatedBox;
  const LocalOrigin l = ToLocal(p, o);
  c.slab[0][0] = -p.hx - l.x;
  c.slab[0][1] = p.hx - l.x;
  c.slab[1][0] = -p.hy - l.y;
  c.slab[1][1] = p.hy - l.y;
  c.cos_yaw = p.cos_yaw;
  c.sin_yaw = p.sin_yaw;
  return c;
}

}  // namespace

ViewBins::ViewBins(const RayCaster& caster, const std::vector<Primitive>& dynamic,
                   const Eigen::Isometry3d& world_T_camera, const nav::CameraIntrinsics& k,
                   double z_limit, double reach, bool hulls)
    : tiles_x_((k.width + kViewTile - 1) / kViewTile),
      tiles_y_((k.height + kViewTile - 1) / kViewTile),
      last_column_(k.width - 1) {
  const Eigen::Vector3d o = world_T_camera.translation();
  const Eigen::Matrix3d camera_R_world = world_T_camera.linear().transpose();
  std::vector<int> ids;
  std::vector<std::uint8_t> seen(caster.primitives().size(), 0);
  const Eigen::Vector2d r = Eigen::Vector2d::Constant(reach);
  caster.grid().Query(o.head<2>() - r, o.head<2>() + r, &ids, &seen);
  // Grid order depends on cells; sort by index so the tie-break below is stable.
  std::sort(ids.begin(), ids.end());

  struct InView {
    ViewCandidate candidate;
    int rect[4];
    int order;
    int hull_first;
    int hull_count;
  };
  std::vector<Eigen::Vector2d> points;  // every candidate's hull, in in_view order
  std::vector<InView> in_view;
  in_view.reserve(ids.size() + dynamic.size());
  auto consider = [&](const Primitive& p, int order) {
    InView v;
    double z_near = 0;
    const std::size_t first = points.size();
    if (!ProjectBounds(p, camera_R_world, o, k, z_limit, &z_near, v.rect,
                       hulls ? &points : nullptr)) {
      points.resize(first);
      return;
    }
    v.hull_first = static_cast<int>(first);
    v.hull_count = hulls ? ConvexHullInPlace(&points, first) : 0;
    v.candidate = Prepare(p, o);
    v.candidate.z_near = z_near;
    v.order = order;
    in_view.push_back(v);
  };
  for (int id : ids) consider(caster.primitives()[id], id);
  const int n_static = static_cast<int>(caster.primitives().size());
  for (std::size_t i = 0; i < dynamic.size(); ++i) {
    consider(dynamic[i], n_static + static_cast<int>(i));
  }
  std::sort(in_view.begin(), in_view.end(), [](const InView& a, const InView& b) {
    if (a.candidate.z_near != b.candidate.z_near) return a.candidate.z_near < b.candidate.z_near;
    return a.order < b.order;
  });

  // Counting sort into the tiles; filling in z_near order keeps every tile's list sorted.
  const std::size_t n_tiles = static_cast<std::size_t>(tiles_x_) * tiles_y_;
  begin_.assign(n_tiles + 1, 0);
  auto for_each_tile = [&](const InView& v, auto&& fn) {
    for (int ty = v.rect[2] >> kViewTileShift; ty <= v.rect[3] >> kViewTileShift; ++ty) {
      for (int tx = v.rect[0] >> kViewTileShift; tx <= v.rect[1] >> kViewTileShift; ++tx) {
        fn(static_cast<std::size_t>(ty) * tiles_x_ + tx);
      }
    }
  };
  for (const InView& v : in_view) for_each_tile(v, [&](std::size_t t) { ++begin_[t + 1]; });
  for (std::size_t t = 0; t < n_tiles; ++t) begin_[t + 1] += begin_[t];
  items_.resize(begin_[n_tiles]);
  std::vector<std::uint32_t> fill(begin_.begin(), begin_.end() - 1);
  candidates_.reserve(in_view.size());
  if (hulls) {
    hulls_.reserve(in_view.size());
    hull_points_.reserve(points.size());
  }
  for (std::size_t i = 0; i < in_view.size(); ++i) {
    candidates_.push_back(in_view[i].candidate);
    if (hulls) {
      const InView& v = in_view[i];
      hulls_.push_back({static_cast<int>(hull_points_.size()), v.hull_count, v.rect[2], v.rect[3],
                        static_cast<int>(faces_.size()), 0});
      hull_points_.insert(hull_points_.end(), points.begin() + v.hull_first,
                          points.begin() + v.hull_first + v.hull_count);
      hulls_.back().edge_first = static_cast<int>(hull_edges_.size());
      AddEdges(points.data() + v.hull_first, v.hull_count, &hull_edges_);
      hulls_.back().edge_count = static_cast<int>(hull_edges_.size()) - hulls_.back().edge_first;
      AddFaces(v.candidate, camera_R_world, k);
      hulls_.back().face_count = static_cast<int>(faces_.size()) - hulls_.back().face_first;
    }
    for_each_tile(in_view[i],
                  [&](std::size_t t) { items_[fill[t]++] = static_cast<std::uint32_t>(i); });
  }
}

bool ViewBins::RowSpan(std::uint32_t index, int v, int* u0, int* u1) const {
  const Hull& h = hulls_[index];
  const Eigen::Vector2d* p = hull_points_.data() + h.first;
  // The hull's extent in x over the band of rows v +- 1, not just on the line y = v: a row
  // that only grazes the hull within rounding still gets its pixels tested.
  const double band[2] = {v - 1.0, v + 1.0};
  // Selects rather than branches (the compiler keeps branches for these): which points and
  // edges the band meets changes from candidate to candidate, so branches on it are
  // mispredicted. The extremes are the same.
  double x_min = 1e300;
  double x_max = -1e300;
  const Edge* e = hull_edges_.data() + h.edge_first;
#if defined(__SSE2__)
  {
    const __m128d big = _mm_set1_pd(1e300), small = _mm_set1_pd(-1e300);
    const __m128d lo = _mm_set1_pd(band[0]), hi = _mm_set1_pd(band[1]);
    __m128d mins = big, maxs = small;
    for (int i = 0; i < h.count; ++i) {
      const __m128d y = _mm_set1_pd(p[i].y());
      const __m128d x = _mm_set1_pd(p[i].x());
      const __m128d in = _mm_and_pd(_mm_cmpge_pd(y, lo), _mm_cmple_pd(y, hi));
      mins = _mm_min_pd(mins, Select(in, x, big));
      maxs = _mm_max_pd(maxs, Select(in, x, small));
    }
    // Both band lines at once.
    NarrowByEdges(e, h.edge_count, _mm_set_pd(band[1], band[0]), &mins, &maxs);
    x_min = std::min(_mm_cvtsd_f64(mins), _mm_cvtsd_f64(_mm_unpackhi_pd(mins, mins)));
    x_max = std::max(_mm_cvtsd_f64(maxs), _mm_cvtsd_f64(_mm_unpackhi_pd(maxs, maxs)));
  }
#else
  for (int i = 0; i < h.count; ++i) {
    if (p[i].y() >= band[0] && p[i].y() <= band[1]) {
      x_min = std::min(x_min, p[i].x());
      x_max = std::max(x_max, p[i].x());
    }
  }
  for (int i = 0; i < h.edge_count; ++i) {
    for (const double y : band) {
      if (y < e[i].y0 || y > e[i].y1) continue;
      const double x = e[i].x0 + (y - e[i].y0) * e[i].slope;
      x_min = std::min(x_min, x);
      x_max = std::max(x_max, x);
    }
  }
#endif
  if (x_min > x_max || x_max < -1 || x_min > last_column_ + 1) return false;
  *u0 = static_cast<int>(std::clamp(std::floor(x_min) - 1, 0.0, last_column_));
  *u1 = static_cast<int>(std::clamp(std::ceil(x_max) + 1, 0.0, last_column_));
  return true;
}

void ViewBins::AddEdges(const Eigen::Vector2d* p, int n, std::vector<Edge>* out) {
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = p[i];
    const Eigen::Vector2d& b = p[(i + 1) % n];
    if (a.y() == b.y()) continue;
    const Eigen::Vector2d& lo = a.y() < b.y() ? a : b;
    const Eigen::Vector2d& hi = a.y() < b.y() ? b : a;
    out->push_back({lo.y(), hi.y(), lo.x(), (hi.x() - lo.x()) / (hi.y() - lo.y())});
  }
}

void ViewBins::AddFaces(const ViewCandidate& c, const Eigen::Matrix3d& camera_R_world,
                        const nav::CameraIntrinsics& k) {
  if (c.kind == ViewCandidate::Kind::kCylinder) return;
  // The candidate's axes in the world: aligned boxes use world x and y, rotated ones their own.
  const bool aligned = c.kind == ViewCandidate::Kind::kAlignedBox;
  const Eigen::Vector3d axes[3] = {
      aligned ? Eigen::Vector3d::UnitX() : Eigen::Vector3d(c.cos_yaw, c.sin_yaw, 0.0),
      aligned ? Eigen::Vector3d::UnitY() : Eigen::Vector3d(-c.sin_yaw, c.cos_yaw, 0.0),
      Eigen::Vector3d::UnitZ()};
  for (int axis = 0; axis < 3; ++axis) {
    for (int negative = 0; negative < 2; ++negative) {
      // Lower bound (negative = 0): entered by rays moving up the axis, seen only from below
      // it; the upper bound the other way round. A face whose plane holds the origin is seen
      // edge on: no interior.
      const double bound = c.slab[axis][negative];
      if (negative == 0 ? !(bound > 0) : !(bound < 0)) continue;
      const int a1 = (axis + 1) % 3;
      const int a2 = (axis + 2) % 3;
      const int order[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};  // around the rectangle
      Eigen::Vector3d q[4];
      for (int i = 0; i < 4; ++i) {
        const Eigen::Vector3d w = bound * axes[axis] + c.slab[a1][order[i][0]] * axes[a1] +
                                  c.slab[a2][order[i][1]] * axes[a2];
        q[i] = camera_R_world * w;
      }
      // Clipped to the near plane (one convex polygon stays convex), then projected.
      Eigen::Vector2d poly[8];
      int n = 0;
      for (int i = 0; i < 4; ++i) {
        const Eigen::Vector3d& a = q[i];
        const Eigen::Vector3d& b = q[(i + 1) % 4];
        const bool a_in = a.z() > kNearClip;
        const bool b_in = b.z() > kNearClip;
        auto project = [&](const Eigen::Vector3d& p) {
          poly[n++] = {k.fx * p.x() / p.z() + k.cx, k.fy * p.y() / p.z() + k.cy};
        };
        if (a_in) project(a);
        if (a_in != b_in) {
          const double s = (kNearClip - a.z()) / (b.z() - a.z());
          Eigen::Vector3d m = a + s * (b - a);
          m.z() = kNearClip;
          project(m);
        }
      }
      if (n < 3) continue;
      const int f = 2 * axis + negative;
      const int face = (aligned && f < 4) ? c.face_map[f] : f;
      Face f_new;
      f_new.first = static_cast<int>(face_edges_.size());
      AddEdges(poly, n, &face_edges_);
      f_new.count = static_cast<int>(face_edges_.size()) - f_new.first;
      f_new.y_min = 1e300;
      f_new.y_max = -1e300;
      for (int i = 0; i < n; ++i) {
        f_new.y_min = std::min(f_new.y_min, poly[i].y());
        f_new.y_max = std::max(f_new.y_max, poly[i].y());
      }
      f_new.axis = axis;
      f_new.face = face;
      f_new.bound = bound;
      faces_.push_back(f_new);
    }
  }
}

namespace {

// The x-interval of a convex polygon (as edges) on the line y: false when the line misses it.
template <class Edge>
bool PolygonInterval(const Edge* e, int n, double y, double* x0, double* x1) {
  double lo = 1e300;
  double hi = -1e300;
#if defined(__SSE2__)
  // Selects, not branches (see RowSpan).
  __m128d l = _mm_set1_pd(1e300), h = _mm_set1_pd(-1e300);
  NarrowByEdges(e, n, _mm_set1_pd(y), &l, &h);
  lo = _mm_cvtsd_f64(l);
  hi = _mm_cvtsd_f64(h);
#else
  for (int i = 0; i < n; ++i) {
    if (y < e[i].y0 || y > e[i].y1) continue;
    const double x = e[i].x0 + (y - e[i].y0) * e[i].slope;
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
#endif
  *x0 = lo;
  *x1 = hi;
  return lo <= hi;
}

}  // namespace

int ViewBins::RowFaceRuns(std::uint32_t index, int v, FaceRun runs[3]) const {
  // A pixel is in a run when the square of side 2 kMargin around its image point lies inside
  // the face's polygon: the polygon's intervals on the rows v +- kMargin, narrowed by kMargin
  // (the polygon is convex, so the square's corners being inside suffice).
  constexpr double kMargin = 0.01;  // px
  const Hull& h = hulls_[index];
  int n = 0;
  for (int i = 0; i < h.face_count; ++i) {
    const Face& f = faces_[h.face_first + i];
    if (v + kMargin < f.y_min || v - kMargin > f.y_max) continue;
    const Edge* p = face_edges_.data() + f.first;
    double a0 = 0, a1 = 0, b0 = 0, b1 = 0;
    if (!PolygonInterval(p, f.count, v - kMargin, &a0, &a1)) continue;
    if (!PolygonInterval(p, f.count, v + kMargin, &b0, &b1)) continue;
    const double lo = std::max(a0, b0) + kMargin;
    const double hi = std::min(a1, b1) - kMargin;
    if (!(lo <= hi) || hi < 0 || lo > last_column_) continue;
    const int u0 = static_cast<int>(std::ceil(std::max(lo, 0.0)));
    const int u1 = static_cast<int>(std::floor(std::min(hi, last_column_)));
    if (u0 > u1) continue;
    FaceRun& r = runs[n++];
    r = {u0, u1, f.axis, f.face, f.bound};
    for (int j = n - 1; j > 0 && runs[j].u0 < runs[j - 1].u0; --j) std::swap(runs[j], runs[j - 1]);
  }
  return n;
}

}  // namespace autochair::hw::sim
