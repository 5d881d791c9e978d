#include "nav/perception/normals.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "nav/perception/depth_noise.h"

namespace autochair::nav::perception {
namespace {

// Beyond this many full-resolution pixels the window stops growing near the camera: there
// the noise is millimetres and a wider window would only blur edges.
constexpr int kMaxSpanFullPixels = 16;
// A neighbour farther in depth than a surface inclined this steeply could produce (tan 80°)
// lies across a silhouette.
constexpr float kMaxIncidenceSlope = 5.7f;
constexpr float kJumpMargin = 0.02f;  // m, on top of the slope allowance (depth noise)

struct Neighbourhood {
  const OrganizedCloud& cloud;
  int u;
  int v;
  float depth;
  float jump_per_pixel;           // allowed depth difference per pixel of offset, m
  float inverse_depth_tolerance;  // allowed second difference of 1/depth, 1/m

  float DepthOf(const Eigen::Vector3f* p) const {
    return cloud.depth[static_cast<std::size_t>(p - cloud.points.data())];
  }

  // The neighbour at (u+du, v+dv), or nullptr when outside, invalid or across a depth jump.
  const Eigen::Vector3f* At(int du, int dv) const {
    const int uu = u + du;
    const int vv = v + dv;
    if (uu < 0 || vv < 0 || uu >= cloud.width || vv >= cloud.height) return nullptr;
    const int j = vv * cloud.width + uu;
    if (!cloud.valid(j)) return nullptr;
    const float allowed = jump_per_pixel * static_cast<float>(std::abs(du) + std::abs(dv));
    if (std::abs(cloud.depth[j] - depth) > allowed + kJumpMargin) return nullptr;
    return &cloud.points[j];
  }
};

// Inverse depth is affine in pixel coordinates on any plane, so its second difference across
// the centre is zero there up to noise; more than this many sigmas of it means the two sides
// lie on different surfaces (a step's edge, a corner, a silhouette).
constexpr float kCurvatureSigmas = 4.0f;
constexpr float kSecondDifferenceNoise = 2.45f;  // sqrt(1 + 1 + 4): noise gain of (a + b - 2c)

bool SameSurface(float inv_a, float inv_centre, float inv_b, float tolerance) {
  return std::abs(inv_a + inv_b - 2.0f * inv_centre) <= tolerance;
}

// The difference across the centre along image direction (du, dv): central when both sides
// lie on the centre's surface, else one-sided towards the side that changes least (more likely
// the centre's own surface). A one-sided difference must itself pass the same-surface test with
// the next point out on that side when there is one (at the image border, beside a hole).
// Returns false when no side is usable.
struct InverseDepthSum {
  float sum = 0.0f;
  int count = 0;
};

bool Difference(const Neighbourhood& nb, int du, int dv, Eigen::Vector3f& out,
                InverseDepthSum& smooth) {
  const Eigen::Vector3f& centre = nb.cloud.points[nb.v * nb.cloud.width + nb.u];
  const Eigen::Vector3f* plus = nb.At(du, dv);
  const Eigen::Vector3f* minus = nb.At(-du, -dv);
  const float inv_c = 1.0f / nb.depth;
  if (plus && minus) {
    const float inv_p = 1.0f / nb.DepthOf(plus);
    const float inv_m = 1.0f / nb.DepthOf(minus);
    if (SameSurface(inv_p, inv_c, inv_m, nb.inverse_depth_tolerance)) {
      out = *plus - *minus;
      smooth.sum += inv_p + inv_m;
      smooth.count += 2;
      return true;
    }
    if (std::abs(inv_p - inv_c) <= std::abs(inv_m - inv_c)) {
      minus = nullptr;
    } else {
      plus = nullptr;
    }
  }
  const int sign = plus ? 1 : -1;
  const Eigen::Vector3f* side = plus ? plus : minus;
  if (!side) return false;
  if (const Eigen::Vector3f* beyond = nb.At(2 * sign * du, 2 * sign * dv)) {
    if (!SameSurface(1.0f / nb.DepthOf(beyond), 1.0f / nb.DepthOf(side), inv_c,
                     nb.inverse_depth_tolerance)) {
      return false;
    }
  }
  out = sign > 0 ? Eigen::Vector3f(*side - centre) : Eigen::Vector3f(centre - *side);
  return true;
}

// Adds the normal of the plane spanned by a and b, turned to face the camera, weighted by
// `weight` (the two estimates' spans differ by sqrt(2) per vector, their products by 2).
void Accumulate(const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                const Eigen::Vector3f& to_camera, float weight, Eigen::Vector3f& sum) {
  Eigen::Vector3f n = a.cross(b);
  if (n.dot(to_camera) < 0.0f) n = -n;
  sum += weight * n;
}

}  // namespace

LocalSurfaces EstimateSurfaces(const OrganizedCloud& cloud, const DepthRays& rays, float window) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  LocalSurfaces out;
  out.normals.assign(cloud.points.size(), Eigen::Vector3f(nan, nan, nan));
  out.points = cloud.points;
  const int max_k = std::max(1, kMaxSpanFullPixels / std::max(rays.stride_x(), rays.stride_y()));
  const float pixel_angle = rays.pixel_angle();
  for (int v = 0; v < cloud.height; ++v) {
    for (int u = 0; u < cloud.width; ++u) {
      const int i = v * cloud.width + u;
      if (!cloud.valid(i)) continue;
      const float depth = cloud.depth[i];
      const float spacing = depth * pixel_angle;  // m between neighbouring pixels, roughly
      const int k = std::clamp(static_cast<int>(0.5f * window / spacing + 0.5f), 1, max_k);
      const float inverse_sigma = AxialDepthSigma(depth) / (depth * depth);
      const Neighbourhood nb{cloud,
                             u,
                             v,
                             depth,
                             kMaxIncidenceSlope * spacing,
                             kCurvatureSigmas * kSecondDifferenceNoise * inverse_sigma};
      const Eigen::Vector3f& p = cloud.points[i];
      const Eigen::Vector3f to_camera = rays.origin() - p;
      InverseDepthSum smooth{1.0f / depth, 1};
      Eigen::Vector3f sum = Eigen::Vector3f::Zero();
      Eigen::Vector3f a, b, c, d;
      const bool has_a = Difference(nb, k, 0, a, smooth);
      const bool has_b = Difference(nb, 0, k, b, smooth);
      const bool has_c = Difference(nb, k, k, c, smooth);
      const bool has_d = Difference(nb, k, -k, d, smooth);
      if (has_a && has_b) Accumulate(a, b, to_camera, 1.0f, sum);
      if (has_c && has_d) Accumulate(c, d, to_camera, 0.5f, sum);
      // Squared norm of the sum of cross products: m^4; far below any real pair of spans.
      const float norm2 = sum.squaredNorm();
      if (norm2 > 1e-14f) out.normals[i] = sum / std::sqrt(norm2);
      // On a plane, 1/depth is affine in the image, so the mean over symmetric pairs is the
      // centre's own 1/depth with the noise of up to nine pixels averaged out.
      out.points[i] = rays.origin() + (static_cast<float>(smooth.count) / smooth.sum) * rays.ray(i);
    }
  }
  return out;
}

}  // namespace autochair::nav::perception
