#include "hw/sim/camera/view_bins.h"

#include <algorithm>
#include <cmath>

namespace autochair::hw::sim {
namespace {

// Corners closer to the camera plane than this are clipped before projection, m.
constexpr double kNearClip = 1e-4;

// The pixel rectangle [u0, u1] x [v0, v1] that the primitive's bounding box can cover, and
// its smallest optical depth; false when it is out of view or starts beyond z_limit.
bool ProjectBounds(const Primitive& p, const Eigen::Matrix3d& camera_R_world,
                   const Eigen::Vector3d& camera_in_world, const nav::CameraIntrinsics& k,
                   double z_limit, double* z_near, int rect[4]) {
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
                   double z_limit, double reach)
    : tiles_x_((k.width + kViewTile - 1) / kViewTile),
      tiles_y_((k.height + kViewTile - 1) / kViewTile) {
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
  };
  std::vector<InView> in_view;
  in_view.reserve(ids.size() + dynamic.size());
  auto consider = [&](const Primitive& p, int order) {
    InView v;
    double z_near = 0;
    if (!ProjectBounds(p, camera_R_world, o, k, z_limit, &z_near, v.rect)) return;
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
  for (std::size_t i = 0; i < in_view.size(); ++i) {
    candidates_.push_back(in_view[i].candidate);
    for_each_tile(in_view[i],
                  [&](std::size_t t) { items_[fill[t]++] = static_cast<std::uint32_t>(i); });
  }
}

}  // namespace autochair::hw::sim
