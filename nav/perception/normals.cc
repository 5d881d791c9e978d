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
  float inverse_depth_tolerance = 0.0f;  // allowed second difference of 1/depth, 1/m

  // The neighbour at (u+du, v+dv), or -1 when outside, invalid or across a depth jump.
  // `allowed` is the depth tolerance for the offset: jump_per_pixel * (|du| + |dv|) + margin.
  // kInterior: the whole window, out to twice the offset, lies inside the image (no bounds
  // checks; most pixels).
  template <bool kInterior>
  int At(int du, int dv, float allowed) const {
    if constexpr (!kInterior) {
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
struct InverseDepthSum {
  float sum = 0.0f;
  int count = 0;
};

// A difference of two points of the cloud: points[to] - points[from]; from < 0 when no side
// is usable. Indices, not the vector, so that the subtraction is done once, after the choice.
struct Span {
  int from = -1;
  int to = -1;
};

// `near` and `far` are the depth tolerances at (du, dv) and twice that.
template <bool kInterior>
inline __attribute__((always_inline)) Span Difference(const Neighbourhood& nb, int du, int dv,
                                                      float near, float far,
                                                      InverseDepthSum& smooth) {
  int plus = nb.template At<kInterior>(du, dv, near);
  int minus = nb.template At<kInterior>(-du, -dv, near);
  const float inv_c = nb.inverse_depth;
  if (plus >= 0 && minus >= 0) {
    const float inv_p = nb.inverse_of[plus];
    const float inv_m = nb.inverse_of[minus];
    if (SameSurface(inv_p, inv_c, inv_m, nb.inverse_depth_tolerance)) {
      smooth.sum += inv_p + inv_m;
      smooth.count += 2;
      return {minus, plus};
    }
    if (std::abs(inv_p - inv_c) <= std::abs(inv_m - inv_c)) {
      minus = -1;
    } else {
      plus = -1;
    }
  }
  const int sign = plus >= 0 ? 1 : -1;
  const int side = plus >= 0 ? plus : minus;
  if (side < 0) return {};
  const int beyond = nb.template At<kInterior>(2 * sign * du, 2 * sign * dv, far);
  if (beyond >= 0) {
    if (!SameSurface(nb.inverse_of[beyond], nb.inverse_of[side], inv_c,
                     nb.inverse_depth_tolerance)) {
      return {};
    }
  }
  return sign > 0 ? Span{nb.i, side} : Span{side, nb.i};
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

// The constants of a centre at depth d, m: the window's offset k, the depth tolerances of
// neighbours k, 2k and 4k pixels away and the noise allowance of the second difference.
SurfaceEstimator::DepthConstants ConstantsFor(float d, float window, float pixel_angle, int max_k) {
  SurfaceEstimator::DepthConstants c;
  c.depth = d;
  const float spacing = d * pixel_angle;  // m between neighbouring pixels, roughly
  c.k = std::clamp(static_cast<int>(0.5f * window / spacing + 0.5f), 1, max_k);
  const float inverse_sigma = AxialDepthSigma(d) / (d * d);
  c.jump_per_pixel = kMaxIncidenceSlope * spacing;
  c.allowed_k = c.jump_per_pixel * static_cast<float>(c.k) + kJumpMargin;
  c.allowed_2k = c.jump_per_pixel * static_cast<float>(2 * c.k) + kJumpMargin;
  c.allowed_4k = c.jump_per_pixel * static_cast<float>(4 * c.k) + kJumpMargin;
  c.inverse_tolerance = kCurvatureSigmas * kSecondDifferenceNoise * inverse_sigma;
  return c;
}

// The normal and denoised point of the valid centre pixel of `nb`, whose depth constants are
// `c` (`origin` and `ray` are the camera centre and the pixel's ray). `normal` is left as it
// is when the neighbours span no plane.
template <bool kInterior>
inline __attribute__((always_inline)) void SurfaceOfPixel(const Neighbourhood& nb,
                                                          const SurfaceEstimator::DepthConstants& c,
                                                          const Eigen::Vector3f& origin,
                                                          const Eigen::Vector3f& ray,
                                                          Eigen::Vector3f& normal,
                                                          Eigen::Vector3f& point) {
  const int k = c.k;
  const Eigen::Vector3f to_camera = origin - nb.points[nb.i];
  InverseDepthSum smooth{nb.inverse_depth, 1};
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  const Span a = Difference<kInterior>(nb, k, 0, c.allowed_k, c.allowed_2k, smooth);
  const Span b = Difference<kInterior>(nb, 0, k, c.allowed_k, c.allowed_2k, smooth);
  const Span e = Difference<kInterior>(nb, k, k, c.allowed_2k, c.allowed_4k, smooth);
  const Span f = Difference<kInterior>(nb, k, -k, c.allowed_2k, c.allowed_4k, smooth);
  const Eigen::Vector3f* points = nb.points;
  if (a.from >= 0 && b.from >= 0) {
    Accumulate(points[a.to] - points[a.from], points[b.to] - points[b.from], to_camera, 1.0f, sum);
  }
  if (e.from >= 0 && f.from >= 0) {
    Accumulate(points[e.to] - points[e.from], points[f.to] - points[f.from], to_camera, 0.5f, sum);
  }
  // Squared norm of the sum of cross products: m^4; far below any real pair of spans.
  const float norm2 = sum.squaredNorm();
  if (norm2 > 1e-14f) normal = sum / std::sqrt(norm2);
  // On a plane, 1/depth is affine in the image, so the mean over symmetric pairs is the
  // centre's own 1/depth with the noise of up to nine pixels averaged out.
  point = origin + (static_cast<float>(smooth.count) / smooth.sum) * ray;
}

// Depths tabulated per millimetre up to this (beyond any depth camera's range), m.
constexpr float kMaxTabulatedDepth = 20.0f;

}  // namespace

void SurfaceEstimator::Tabulate(float window, float pixel_angle, int max_k, float max_depth) {
  const int top = static_cast<int>(std::min(max_depth, kMaxTabulatedDepth) * 1000.0f) + 2;
  if (window == window_ && pixel_angle == pixel_angle_ && max_k == max_k_ &&
      static_cast<int>(by_mm_.size()) >= top) {
    return;
  }
  window_ = window;
  pixel_angle_ = pixel_angle;
  max_k_ = max_k;
  by_mm_.resize(std::max(top, 1));
  by_mm_[0] = DepthConstants{};
  by_mm_[0].depth = std::numeric_limits<float>::quiet_NaN();  // matches no depth
  for (int mm = 1; mm < static_cast<int>(by_mm_.size()); ++mm) {
    // The depth DepthToCloud makes of a raw millimetre value, to the bit.
    by_mm_[mm] = ConstantsFor(static_cast<float>(mm) * 0.001f, window, pixel_angle, max_k);
  }
}

void SurfaceEstimator::Estimate(const OrganizedCloud& cloud, const DepthRays& rays, float window,
                                LocalSurfaces& out) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const int n = static_cast<int>(cloud.points.size());
  out.normals.resize(n);
  out.points.resize(n);
  // Per-pixel depth of the valid points (NaN elsewhere, so that every depth-jump test fails)
  // and its inverse, computed once instead of once per use as a neighbour.
  depth_.resize(n);
  inverse_.resize(n);
  float* depth = depth_.data();
  float* inverse = inverse_.data();
  for (int i = 0; i < n; ++i) {
    depth[i] = cloud.valid(i) ? cloud.depth[i] : nan;
    inverse[i] = 1.0f / depth[i];  // NaN stays NaN
  }
  const int max_k = std::max(1, kMaxSpanFullPixels / std::max(rays.stride_x(), rays.stride_y()));
  const float pixel_angle = rays.pixel_angle();
  Tabulate(window, pixel_angle, max_k, cloud.max_range);
  const unsigned tabulated = static_cast<unsigned>(by_mm_.size());
  const Neighbourhood base{cloud.points.data(), cloud.width, cloud.height, depth, inverse};
  const Eigen::Vector3f nan3(nan, nan, nan);
  for (int v = 0; v < cloud.height; ++v) {
    for (int u = 0; u < cloud.width; ++u) {
      const int i = v * cloud.width + u;
      const Eigen::Vector3f& p = cloud.points[i];
      out.normals[i] = nan3;
      out.points[i] = p;
      if (!cloud.valid(i)) continue;
      const float d = depth[i];
      // Camera depths are whole millimetres: look their constants up (any other depth, from a
      // caller's own cloud, gets them computed).
      const int mm = static_cast<int>(d * 1000.0f + 0.5f);
      const DepthConstants c = static_cast<unsigned>(mm) < tabulated && by_mm_[mm].depth == d
                                   ? by_mm_[mm]
                                   : ConstantsFor(d, window, pixel_angle, max_k);
      const int k = c.k;
      Neighbourhood nb = base;
      nb.u = u;
      nb.v = v;
      nb.i = i;
      nb.depth = d;
      nb.inverse_depth = inverse[i];
      nb.inverse_depth_tolerance = c.inverse_tolerance;
      const bool interior =
          u >= 2 * k && v >= 2 * k && u + 2 * k < cloud.width && v + 2 * k < cloud.height;
      if (interior) {
        SurfaceOfPixel<true>(nb, c, rays.origin(), rays.ray(i), out.normals[i], out.points[i]);
      } else {
        SurfaceOfPixel<false>(nb, c, rays.origin(), rays.ray(i), out.normals[i], out.points[i]);
      }
    }
  }
}

LocalSurfaces EstimateSurfaces(const OrganizedCloud& cloud, const DepthRays& rays, float window) {
  LocalSurfaces out;
  SurfaceEstimator().Estimate(cloud, rays, window, out);
  return out;
}

}  // namespace autochair::nav::perception
