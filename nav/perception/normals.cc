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
  const Eigen::Vector3f* points;  // the cloud's
  int width;                      // of the cloud, pixels
  int height;
  const float* depth_of;    // per pixel: depth of a valid point, NaN elsewhere
  const float* inverse_of;  // per pixel: 1 / depth of a valid point, NaN elsewhere
  int u = 0;
  int v = 0;
  int i = 0;  // centre pixel
  float depth = 0.0f;
  float inverse_depth = 0.0f;            // 1 / depth
  float jump_per_pixel = 0.0f;           // allowed depth difference per pixel of offset, m
  float inverse_depth_tolerance = 0.0f;  // allowed second difference of 1/depth, 1/m
  bool interior = false;  // the whole window, out to twice the offset, lies inside the image

  // Depth tolerance of a neighbour `pixels` away (|du| + |dv|), m.
  float Allowed(int pixels) const {
    return jump_per_pixel * static_cast<float>(pixels) + kJumpMargin;
  }

  // The neighbour at (u+du, v+dv), or -1 when outside, invalid or across a depth jump.
  // `allowed` is the depth tolerance for the offset: jump_per_pixel * (|du| + |dv|) + margin.
  int At(int du, int dv, float allowed) const {
    if (!interior) {
      const int uu = u + du;
      const int vv = v + dv;
      if (uu < 0 || vv < 0 || uu >= width || vv >= height) return -1;
    }
    const int j = i + dv * width + du;
    // NaN (invalid neighbour) fails the comparison.
    if (!(std::abs(depth_of[j] - depth) <= allowed)) return -1;
    return j;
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

// `near` and `far` are the depth tolerances at (du, dv) and twice that.
inline __attribute__((always_inline)) bool Difference(const Neighbourhood& nb, int du, int dv,
                                                      float near, float far, Eigen::Vector3f& out,
                                                      InverseDepthSum& smooth) {
  const Eigen::Vector3f* points = nb.points;
  int plus = nb.At(du, dv, near);
  int minus = nb.At(-du, -dv, near);
  const float inv_c = nb.inverse_depth;
  if (plus >= 0 && minus >= 0) {
    const float inv_p = nb.inverse_of[plus];
    const float inv_m = nb.inverse_of[minus];
    if (SameSurface(inv_p, inv_c, inv_m, nb.inverse_depth_tolerance)) {
      out = points[plus] - points[minus];
      smooth.sum += inv_p + inv_m;
      smooth.count += 2;
      return true;
    }
    if (std::abs(inv_p - inv_c) <= std::abs(inv_m - inv_c)) {
      minus = -1;
    } else {
      plus = -1;
    }
  }
  const int sign = plus >= 0 ? 1 : -1;
  const int side = plus >= 0 ? plus : minus;
  if (side < 0) return false;
  const int beyond = nb.At(2 * sign * du, 2 * sign * dv, far);
  if (beyond >= 0) {
    if (!SameSurface(nb.inverse_of[beyond], nb.inverse_of[side], inv_c,
                     nb.inverse_depth_tolerance)) {
      return false;
    }
  }
  const Eigen::Vector3f& centre = points[nb.i];
  out = sign > 0 ? Eigen::Vector3f(points[side] - centre) : Eigen::Vector3f(centre - points[side]);
  return true;
}

// Adds the normal of the plane spanned by a and b, turned to face the camera, weighted by
// `weight` (the two estimates' spans differ by sqrt(2) per vector, their products by 2).
inline __attribute__((always_inline)) void Accumulate(const Eigen::Vector3f& a,
                                                      const Eigen::Vector3f& b,
                                                      const Eigen::Vector3f& to_camera,
                                                      float weight, Eigen::Vector3f& sum) {
  Eigen::Vector3f n = a.cross(b);
  if (n.dot(to_camera) < 0.0f) n = -n;
  sum += weight * n;
}

}  // namespace

LocalSurfaces EstimateSurfaces(const OrganizedCloud& cloud, const DepthRays& rays, float window) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const int n = static_cast<int>(cloud.points.size());
  LocalSurfaces out;
  out.normals.assign(n, Eigen::Vector3f(nan, nan, nan));
  out.points = cloud.points;
  // Per-pixel depth of the valid points (NaN elsewhere, so that every depth-jump test fails)
  // and its inverse, computed once instead of once per use as a neighbour.
  std::vector<float> depth(n);
  std::vector<float> inverse(n);
  for (int i = 0; i < n; ++i) {
    if (cloud.valid(i)) {
      depth[i] = cloud.depth[i];
      inverse[i] = 1.0f / cloud.depth[i];
    } else {
      depth[i] = nan;
      inverse[i] = nan;
    }
  }
  const int max_k = std::max(1, kMaxSpanFullPixels / std::max(rays.stride_x(), rays.stride_y()));
  const float pixel_angle = rays.pixel_angle();
  const Neighbourhood base{cloud.points.data(), cloud.width, cloud.height, depth.data(),
                           inverse.data()};
  for (int v = 0; v < cloud.height; ++v) {
    for (int u = 0; u < cloud.width; ++u) {
      const int i = v * cloud.width + u;
      if (!cloud.valid(i)) continue;
      const float d = cloud.depth[i];
      const float spacing = d * pixel_angle;  // m between neighbouring pixels, roughly
      const int k = std::clamp(static_cast<int>(0.5f * window / spacing + 0.5f), 1, max_k);
      const float inverse_sigma = AxialDepthSigma(d) / (d * d);
      Neighbourhood nb = base;
      nb.u = u;
      nb.v = v;
      nb.i = i;
      nb.depth = d;
      nb.inverse_depth = inverse[i];
      nb.jump_per_pixel = kMaxIncidenceSlope * spacing;
      const float allowed_k = nb.Allowed(k);
      const float allowed_2k = nb.Allowed(2 * k);
      const float allowed_4k = nb.Allowed(4 * k);
      nb.inverse_depth_tolerance = kCurvatureSigmas * kSecondDifferenceNoise * inverse_sigma;
      nb.interior = u >= 2 * k && v >= 2 * k && u + 2 * k < cloud.width && v + 2 * k < cloud.height;
      const Eigen::Vector3f& p = cloud.points[i];
      const Eigen::Vector3f to_camera = rays.origin() - p;
      InverseDepthSum smooth{nb.inverse_depth, 1};
      Eigen::Vector3f sum = Eigen::Vector3f::Zero();
      Eigen::Vector3f a, b, c, e;
      const bool has_a = Difference(nb, k, 0, allowed_k, allowed_2k, a, smooth);
      const bool has_b = Difference(nb, 0, k, allowed_k, allowed_2k, b, smooth);
      const bool has_c = Difference(nb, k, k, allowed_2k, allowed_4k, c, smooth);
      const bool has_d = Difference(nb, k, -k, allowed_2k, allowed_4k, e, smooth);
      if (has_a && has_b) Accumulate(a, b, to_camera, 1.0f, sum);
      if (has_c && has_d) Accumulate(c, e, to_camera, 0.5f, sum);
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
