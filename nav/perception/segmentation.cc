#include "nav/perception/segmentation.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "nav/core/angle.h"
#include "nav/perception/depth_noise.h"
#include "nav/perception/normals.h"

namespace autochair::nav::perception {
namespace {

// Three standard deviations of noise before a height difference counts as a step.
constexpr float kNoiseSigmas = 3.0f;
// Allowance per metre between neighbours for the slope change where a floor meets a ramp, on
// top of the step tolerance (a 10° ramp's foot: tan 10° ≈ 0.18 per metre, half of it here).
constexpr float kSlopeSlack = 0.1f;
// How far from the ground point it hangs on a spoiled-normal point may be absorbed, in units
// of the normal window (the extent over which an edge or noise spoils normals).
constexpr float kAbsorbReachWindows = 1.5f;

struct Context {
  const OrganizedCloud& cloud;
  const std::vector<Eigen::Vector3f>& normals;
  const float* height_sigma;  // vertical noise per pixel, m
};

// Height q should have on the plane through `a` with normal n, m.
float PlaneHeight(const Eigen::Vector3f& a, const Eigen::Vector3f& n, float dx, float dy) {
  return a.z() - (n.x() * dx + n.y() * dy) / n.z();
}

// Whether ground at pixel p continues to candidate q: q lies on p's local plane and p on q's,
// within the step tolerance. Both planes must agree: a normal spoiled at an edge (tilted
// towards a lower floor) must not carry the ground down the step on its own.
bool Continues(const Context& c, int p, int q, float max_step) {
  const Eigen::Vector3f& a = c.cloud.points[p];
  const Eigen::Vector3f& b = c.cloud.points[q];
  const float dx = b.x() - a.x();
  const float dy = b.y() - a.y();
  const float noise = kNoiseSigmas * std::sqrt(c.height_sigma[p] * c.height_sigma[p] +
                                               c.height_sigma[q] * c.height_sigma[q]);
  const float tolerance = std::max(max_step, noise) + kSlopeSlack * std::hypot(dx, dy);
  return std::abs(b.z() - PlaneHeight(a, c.normals[p], dx, dy)) <= tolerance &&
         std::abs(a.z() - PlaneHeight(b, c.normals[q], -dx, -dy)) <= tolerance;
}

}  // namespace

Segmentation Segment(const OrganizedCloud& cloud, const std::vector<Eigen::Vector3f>& normals,
                     const DepthRays& rays, const PerceptionOptions& options) {
  Segmentation out;
  Segmenter().Run(cloud, normals, rays, options, out);
  return out;
}

void Segmenter::Run(const OrganizedCloud& cloud, const std::vector<Eigen::Vector3f>& normals,
                    const DepthRays& rays, const PerceptionOptions& options, Segmentation& out) {
  const int w = cloud.width;
  const int h = cloud.height;
  const int n = w * h;
  const float max_step = static_cast<float>(options.max_step_down);
  const float max_height = static_cast<float>(options.max_obstacle_height);
  const float seed_top = static_cast<float>(0.5 * options.ground_centroid_max);
  const float min_up = static_cast<float>(std::cos(DegToRad(options.normal_threshold_deg)));

  height_sigma_.assign(n, 0.0f);
  candidate_.assign(n, 0);
  ground_.assign(n, 0);
  queue_.clear();
  queue_.reserve(n);
  const Context c{cloud, normals, height_sigma_.data()};
  float* height_sigma = height_sigma_.data();
  std::uint8_t* candidate = candidate_.data();
  std::uint8_t* ground = ground_.data();
  std::vector<int>& queue = queue_;
  for (int i = 0; i < n; ++i) {
    if (!cloud.valid(i)) continue;
    height_sigma[i] = AxialDepthSigma(cloud.depth[i]) * rays.vertical_fraction(i);
    const float z = cloud.points[i].z();
    if (z > max_height || !(normals[i].z() >= min_up)) continue;  // NaN normals fail too
    candidate[i] = 1;
    if (z >= -max_step && z <= seed_top) {
      ground[i] = 1;
      queue.push_back(i);
    }
  }

  // Region growing from the floor-level seeds over 4-neighbours.
  // The 4-neighbours of p in the order right, left, below, above; -1 outside the image.
  auto neighbours = [&](int p, int(&q)[4]) {
    const int u = p % w;
    q[0] = u == w - 1 ? -1 : p + 1;
    q[1] = u == 0 ? -1 : p - 1;
    q[2] = p + w < n ? p + w : -1;
    q[3] = p - w;  // negative on the first row
  };
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const int p = queue[head];
    int qs[4];
    neighbours(p, qs);
    for (const int q : qs) {
      if (q < 0 || !candidate[q] || ground[q]) continue;
      if (!Continues(c, p, q, max_step)) continue;
      ground[q] = 1;
      queue.push_back(q);
    }
  }

  // Absorb points with spoiled normals that lie on the plane of the ground point they hang on.
  // Each carries its anchor so a chain cannot creep up a wall one small step at a time.
  const float reach = kAbsorbReachWindows * kDefaultNormalWindow;
  anchor_.assign(n, -1);
  int* anchor = anchor_.data();
  for (int p : queue) anchor[p] = p;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const int p = queue[head];
    const int a = anchor[p];
    const Eigen::Vector3f& pa = cloud.points[a];
    const Eigen::Vector3f& na = normals[a];
    int qs[4];
    neighbours(p, qs);
    for (const int q : qs) {
      if (q < 0 || ground[q] || !cloud.valid(q)) continue;
      const Eigen::Vector3f& pq = cloud.points[q];
      if (pq.z() > max_height) continue;
      const float dx = pq.x() - pa.x();
      const float dy = pq.y() - pa.y();
      if (p != a && std::hypot(dx, dy) > reach) continue;
      const float plane_z = PlaneHeight(pa, na, dx, dy);
      // On the anchor's plane, and not far above or below the anchor itself: the plane of a
      // ground point at the foot of a steep ramp is already tilted towards it, and following
      // that tilt alone would creep up the ramp.
      const float tolerance = std::max(max_step, kNoiseSigmas * c.height_sigma[q]);
      if (std::abs(pq.z() - plane_z) > tolerance || std::abs(pq.z() - pa.z()) > tolerance) {
        continue;
      }
      ground[q] = 1;
      anchor[q] = a;
      queue.push_back(q);
    }
  }

  out.labels.assign(n, PointLabel::kIgnored);
  out.dropoff_edges.clear();
  const Eigen::Vector3f& origin = rays.origin();
  for (int i = 0; i < n; ++i) {
    const float depth = cloud.depth[i];
    if (depth <= 0.0f) continue;  // no return: unknown, never free
    const bool valid = cloud.valid(i);
    if (valid) {
      const float z = cloud.points[i].z();
      if (z > max_height) {
        out.labels[i] = PointLabel::kIgnored;
      } else if (ground[i]) {
        out.labels[i] = PointLabel::kGround;
      } else if (z < -max_step) {
        out.labels[i] = PointLabel::kDropOff;
      } else {
        out.labels[i] = PointLabel::kObstacle;
      }
    }
    if (valid && ground[i]) continue;
    // A return below the floor, in range or beyond it: the floor where its ray crossed z = 0 is
    // missing. Near returns cannot be below the floor (the floor would have stopped them first).
    if (depth < cloud.min_range) continue;
    const float z = valid ? cloud.points[i].z() : origin.z() + depth * rays.ray(i).z();
    if (z >= -max_step) continue;
    const float crossing = rays.floor_depth(i);
    if (crossing < cloud.min_range || crossing > cloud.max_range) continue;
    Eigen::Vector3f edge = origin + crossing * rays.ray(i);
    edge.z() = 0.0f;
    out.dropoff_edges.push_back(edge);
  }
}

LabeledCloud ToLabeledCloud(const OrganizedCloud& cloud, const Segmentation& segmentation) {
  LabeledCloud out;
  ToLabeledCloud(cloud, segmentation, out);
  return out;
}

void ToLabeledCloud(const OrganizedCloud& cloud, const Segmentation& segmentation,
                    LabeledCloud& out) {
  // Sized for every pixel (Eigen leaves the points uninitialised), written in place and cut to
  // the points kept: no per-point capacity checks.
  const std::size_t bound = cloud.points.size() + segmentation.dropoff_edges.size();
  out.points.resize(bound);
  out.labels.resize(bound);
  std::size_t k = 0;
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    if (!cloud.valid(static_cast<int>(i))) continue;
    out.points[k] = cloud.points[i];
    out.labels[k] = segmentation.labels[i];
    ++k;
  }
  for (const Eigen::Vector3f& p : segmentation.dropoff_edges) {
    out.points[k] = p;
    out.labels[k] = PointLabel::kDropOff;
    ++k;
  }
  out.points.resize(k);
  out.labels.resize(k);
}

}  // namespace autochair::nav::perception
