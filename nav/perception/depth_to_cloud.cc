#include "nav/perception/depth_to_cloud.h"

#include <algorithm>
#include <limits>
#include <string>

namespace autochair::nav::perception {

namespace {

// IsFlyingPixel, inlined into the per-pixel loop of DepthToCloud.
inline __attribute__((always_inline)) bool FlyingPixel(const std::uint16_t* depth_mm, int width,
                                                       int height, int x, int y) {
  const int d = depth_mm[static_cast<std::size_t>(y) * width + x];
  // Jumps below 5 cm, or 3% of the depth, are surfaces seen at a slant (a far floor's rows),
  // not mixed pixels.
  const int gap = std::max(50, d * 3 / 100);
  auto between = [&](int a, int b) {
    if (a == 0 || b == 0) return false;  // a missing neighbour says nothing
    const int lo = std::min(a, b), hi = std::max(a, b);
    return d - lo > gap && hi - d > gap;
  };
  auto apart = [&](int n) { return n != 0 && std::abs(d - n) > gap; };
  // Between its two neighbours; or, when both pixels at an edge are mixed, between the pixels
  // two out while standing apart from both neighbours (a thin object's pixels agree with theirs).
  const std::size_t i = static_cast<std::size_t>(y) * width + x;
  for (const std::size_t step : {std::size_t{1}, static_cast<std::size_t>(width)}) {
    const int pos = step == 1 ? x : y;
    const int size = step == 1 ? width : height;
    if (pos < 1 || pos + 1 >= size) continue;
    const int before = depth_mm[i - step], after = depth_mm[i + step];
    // Both tests need the pixel apart from both neighbours: the usual smooth surface stops here.
    if (!apart(before) || !apart(after)) continue;
    if (between(before, after)) return true;
    if (pos >= 2 && pos + 2 < size && between(depth_mm[i - 2 * step], depth_mm[i + 2 * step])) {
      return true;
    }
  }
  return false;
}

}  // namespace

bool IsFlyingPixel(const std::uint16_t* depth_mm, int width, int height, int x, int y) {
  return FlyingPixel(depth_mm, width, height, x, y);
}

Status DepthToCloud(const RgbdFrame& frame, const DepthRays& rays, double min_range,
                    double max_range, OrganizedCloud& cloud) {
  const std::size_t expected =
      static_cast<std::size_t>(rays.full_width()) * static_cast<std::size_t>(rays.full_height());
  cloud.valid_count = 0;
  if (frame.intrinsics.width != rays.full_width() ||
      frame.intrinsics.height != rays.full_height() || frame.depth_mm.size() != expected) {
    cloud.points.clear();
    cloud.depth.clear();
    return Status::Error("frame_size_mismatch",
                         "depth image is " + std::to_string(frame.intrinsics.width) + "x" +
                             std::to_string(frame.intrinsics.height) + " with " +
                             std::to_string(frame.depth_mm.size()) + " pixels, expected " +
                             std::to_string(rays.full_width()) + "x" +
                             std::to_string(rays.full_height()));
  }
  cloud.width = rays.width();
  cloud.height = rays.height();
  cloud.min_range = static_cast<float>(min_range);
  cloud.max_range = static_cast<float>(max_range);
  const int n = rays.size();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const Eigen::Vector3f nan3(nan, nan, nan);
  // Every pixel is written below: no clearing pass.
  cloud.points.resize(n);
  cloud.depth.resize(n);
  // Compare in millimetres: the image's own unit, so the loop does no float work for rejects.
  const float min_mm = static_cast<float>(min_range * 1000.0);
  const float max_mm = static_cast<float>(max_range * 1000.0);
  const Eigen::Vector3f& origin = rays.origin();
  int valid = 0;
  for (int v = 0; v < cloud.height; ++v) {
    const std::uint16_t* row =
        frame.depth_mm.data() + static_cast<std::size_t>(v) * rays.stride_y() * rays.full_width();
    for (int u = 0; u < cloud.width; ++u) {
      const std::uint16_t raw = row[u * rays.stride_x()];
      const int i = v * cloud.width + u;
      const float depth = raw * 0.001f;
      cloud.depth[i] = depth;  // 0 for no return
      cloud.points[i] = nan3;
      if (raw == 0) continue;
      const float mm = static_cast<float>(raw);
      if (mm < min_mm || mm > max_mm) continue;
      if (FlyingPixel(frame.depth_mm.data(), rays.full_width(), rays.full_height(),
                      u * rays.stride_x(), v * rays.stride_y())) {
        continue;
      }
      cloud.points[i] = origin + depth * rays.ray(i);
      ++valid;
    }
  }
  cloud.valid_count = valid;
  if (valid == 0) {
    return Status::Error("no_valid_depth", "no pixel has a depth between " +
                                               std::to_string(min_range) + " and " +
                                               std::to_string(max_range) + " m");
  }
  return Status::Ok();
}

Result<OrganizedCloud> DepthToCloud(const RgbdFrame& frame, const DepthRays& rays, double min_range,
                                    double max_range) {
  OrganizedCloud cloud;
  if (Status s = DepthToCloud(frame, rays, min_range, max_range, cloud); !s.ok()) return s;
  return cloud;
}

}  // namespace autochair::nav::perception
