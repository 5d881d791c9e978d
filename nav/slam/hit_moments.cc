#include "nav/slam/hit_moments.h"

#include <cmath>

namespace autochair::nav::slam {

void HitMoments::Add(const Eigen::Vector2d& hit) {
  const int x = static_cast<int>(std::floor(hit.x() / resolution_));
  const int y = static_cast<int>(std::floor(hit.y() / resolution_));
  const double u = hit.x() - x * resolution_, v = hit.y() - y * resolution_;
  Moments& m = cells_[Key(x, y)];
  m.n += 1;
  m.sx += u;
  m.sy += v;
  m.sxx += u * u;
  m.sxy += u * v;
  m.syy += v * v;
}

bool HitMoments::SurfaceAt(const Eigen::Vector2d& p, int min_count, Surface& out) const {
  const int cx = static_cast<int>(std::floor(p.x() / resolution_));
  const int cy = static_cast<int>(std::floor(p.y() / resolution_));
  // Pool relative to the centre cell's corner: shift each cell's sums by its offset.
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      auto it = cells_.find(Key(cx + dx, cy + dy));
      if (it == cells_.end()) continue;
      const Moments& m = it->second;
      const double ox = dx * resolution_, oy = dy * resolution_;
      n += m.n;
      sx += m.sx + m.n * ox;
      sy += m.sy + m.n * oy;
      sxx += m.sxx + 2 * ox * m.sx + m.n * ox * ox;
      syy += m.syy + 2 * oy * m.sy + m.n * oy * oy;
      sxy += m.sxy + ox * m.sy + oy * m.sx + m.n * ox * oy;
    }
  }
  if (n < min_count) return false;
  const double mx = sx / n, my = sy / n;
  const double cxx = sxx / n - mx * mx, cyy = syy / n - my * my, cxy = sxy / n - mx * my;
  out.mean = Eigen::Vector2d(cx * resolution_ + mx, cy * resolution_ + my);
  out.count = static_cast<int>(n);
  // The normal is the direction of least scatter; a blob (a corner, a post) has none.
  const double half_trace = 0.5 * (cxx + cyy);
  const double root = std::sqrt(std::max(0.0, 0.25 * (cxx - cyy) * (cxx - cyy) + cxy * cxy));
  const double small = half_trace - root, large = half_trace + root;
  if (large <= 0 || small > 0.1 * large) {
    out.normal.setZero();
    return true;
  }
  // Eigenvector of `small`: (cxy, small - cxx) or (small - cyy, cxy), whichever is longer.
  Eigen::Vector2d a(cxy, small - cxx), b(small - cyy, cxy);
  const Eigen::Vector2d v = a.squaredNorm() > b.squaredNorm() ? a : b;
  out.normal = v.norm() > 0 ? Eigen::Vector2d(v.normalized()) : Eigen::Vector2d::Zero();
  if (out.normal.isZero()) out.normal = cxx < cyy ? Eigen::Vector2d(1, 0) : Eigen::Vector2d(0, 1);
  return true;
}

}  // namespace autochair::nav::slam
