#include "nav/perception/obstacle_tracker.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "nav/perception/laser_scan.h"

namespace autochair::nav::perception {
namespace {

// A track in view but not seen this many frames in a row is gone.
constexpr int kMaxMisses = 2;
// A partial sighting's centre lies within the person's disc, give or take this (the track's
// prediction drifts while only parts of them are seen), m.
constexpr double kSightingSlackM = 0.1;

std::int64_t Key(int x, int y) {
  return (static_cast<std::int64_t>(x) << 32) ^ static_cast<std::uint32_t>(y);
}

}  // namespace

bool ObstacleTracker::SeenWhole(const LaserScan& scan, int first_bin, double first_range,
                                int last_bin, double last_range) const {
  const int n = static_cast<int>(scan.ranges.size());
  if (n == 0) return false;
  // Bins wrap round the full circle.
  auto seen_past = [&](int bin, double range) {
    const float r = scan.ranges[static_cast<std::size_t>(((bin % n) + n) % n)];
    return !std::isnan(r) && r >= range - options_.partial_margin_m;
  };
  for (int k = 1; k <= options_.partial_bins; ++k) {
    if (!seen_past(first_bin - k, first_range) || !seen_past(last_bin + k, last_range)) {
      return false;
    }
  }
  return true;
}

std::vector<ObstacleTracker::Cluster> ObstacleTracker::Clusters(
    const std::vector<Eigen::Vector2d>& points, const Pose2& sensor, const LaserScan& scan) const {
  const Pose2 base_T_map = sensor.inverse();
  const bool has_scan = !scan.ranges.empty() && scan.angle_increment > 0;
  // Connected components of the occupied cells of a grid of cluster_gap_m cells.
  const double cell = options_.cluster_gap_m;
  std::unordered_map<std::int64_t, std::vector<int>> cells;
  for (int i = 0; i < static_cast<int>(points.size()); ++i) {
    if (!points[i].allFinite()) continue;
    const int x = static_cast<int>(std::floor(points[i].x() / cell));
    const int y = static_cast<int>(std::floor(points[i].y() / cell));
    cells[Key(x, y)].push_back(i);
  }
  std::vector<Cluster> out;
  std::unordered_map<std::int64_t, bool> done;
  std::vector<std::pair<int, int>> stack;
  for (const auto& [key, first] : cells) {
    if (done[key]) continue;
    done[key] = true;
    const Eigen::Vector2d p0 = points[first.front()];
    stack.assign(1, {static_cast<int>(std::floor(p0.x() / cell)),
                     static_cast<int>(std::floor(p0.y() / cell))});
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    Eigen::Vector2d lo = p0, hi = p0;
    int count = 0;
    // The cluster's angular ends as the sensor saw them: bearings relative to the first point
    // (no wrap inside a cluster), with the ranges there.
    const Eigen::Vector2d b0 = base_T_map * p0;
    const double bearing0 = std::atan2(b0.y(), b0.x());
    double min_rel = 0, max_rel = 0, min_range = b0.norm(), max_range = b0.norm();
    while (!stack.empty()) {
      const auto [x, y] = stack.back();
      stack.pop_back();
      for (int i : cells[Key(x, y)]) {
        sum += points[i];
        lo = lo.cwiseMin(points[i]);
        hi = hi.cwiseMax(points[i]);
        ++count;
        const Eigen::Vector2d b = base_T_map * points[i];
        const double rel = std::remainder(std::atan2(b.y(), b.x()) - bearing0, 2 * M_PI);
        if (rel < min_rel) {
          min_rel = rel;
          min_range = b.norm();
        }
        if (rel > max_rel) {
          max_rel = rel;
          max_range = b.norm();
        }
      }
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const std::int64_t k = Key(x + dx, y + dy);
          if ((dx == 0 && dy == 0) || !cells.count(k) || done[k]) continue;
          done[k] = true;
          stack.emplace_back(x + dx, y + dy);
        }
      }
    }
    const Eigen::Vector2d extent = hi - lo;
    if (count < options_.min_cluster_points || extent.maxCoeff() > options_.max_cluster_size_m) {
      continue;
    }
    // Half the larger side, not of the diagonal: a person's visible half-disc spans their
    // width across the view and half of it in depth, so the diagonal would add 0.03 m to a
    // 0.25 m person, and two lanes of people in a 2 m corridor would leave a waiting chair no
    // room between them.
    bool whole = true;
    if (has_scan) {
      auto bin = [&](double rel) {
        return static_cast<int>(
            std::floor((bearing0 + rel - scan.angle_min) / scan.angle_increment));
      };
      whole = SeenWhole(scan, bin(min_rel), min_range, bin(max_rel), max_range);
    }
    out.push_back({sum / count, 0.5 * extent.maxCoeff(), whole});
  }
  return out;
}

void ObstacleTracker::Update(Time stamp, const std::vector<Eigen::Vector2d>& points,
                             const Pose2& sensor, const LaserScan& scan) {
  const std::vector<Cluster> clusters = Clusters(points, sensor, scan);
  // Predict every track to this frame.
  for (Track& t : tracks_) {
    const double dt = ToSeconds(stamp - t.stamp);
    if (dt > 0) {
      t.position += dt * t.velocity;
      t.stamp = stamp;
    }
  }
  // Greedy nearest-first association within the gate.
  struct Pair {
    double d;
    std::size_t track, cluster;
  };
  std::vector<Pair> pairs;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    for (std::size_t j = 0; j < clusters.size(); ++j) {
      const double d = (tracks_[i].position - clusters[j].centre).norm();
      if (d <= options_.gate_m) pairs.push_back({d, i, j});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.d < b.d; });
  std::vector<bool> track_used(tracks_.size(), false), cluster_used(clusters.size(), false);
  for (const Pair& p : pairs) {
    if (track_used[p.track] || cluster_used[p.cluster]) continue;
    track_used[p.track] = cluster_used[p.cluster] = true;
    Track& t = tracks_[p.track];
    const Cluster& c = clusters[p.cluster];
    if (!c.whole) {
      // Seen, so not missed; its centre says little of where the person is going, but the
      // memory took in what was seen of them there: their trail, to forget once they leave.
      // Only what lies within the person (a wall's stub beside them is no trail of theirs).
      AddTrailPoint(t, t.position);
      if (Within(t, c.centre, t.position)) AddTrailPoint(t, c.centre);
      continue;
    }
    const double dt = ToSeconds(stamp - t.last_seen);
    const Eigen::Vector2d residual = c.centre - t.position;
    t.position += options_.position_gain * residual;
    if (dt > 1e-3) t.velocity += (options_.velocity_gain / dt) * residual;
    const double speed = t.velocity.norm();
    if (speed > options_.max_speed) t.velocity *= options_.max_speed / speed;
    t.radius = std::max(options_.min_radius_m,
                        0.7 * t.radius + 0.3 * (c.radius + options_.radius_margin_m));
    t.last_seen = stamp;
    ++t.updates;
    t.misses = 0;
    AddTrailPoint(t, c.centre);
    AdoptPartialSightings(t, stamp);
  }
  // Tracks not seen: kept while out of view (predicted on), dropped when they should show.
  std::vector<Track> kept;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    Track& t = tracks_[i];
    if (!track_used[i]) {
      if (ScanSeesPast(scan, sensor, t.position, options_.view_margin_m)) ++t.misses;
      if (t.misses >= kMaxMisses || ToSeconds(stamp - t.last_seen) > options_.coast_s) continue;
    }
    kept.push_back(t);
  }
  tracks_ = std::move(kept);
  // Partial sightings nobody is tracked at yet: kept for a while, for the track the person
  // gets once seen whole (the first glimpse at the edge of the view is of them too).
  const auto stale = [&](const Sighting& o) {
    return ToSeconds(stamp - o.stamp) > options_.coast_s;
  };
  partial_sightings_.erase(
      std::remove_if(partial_sightings_.begin(), partial_sightings_.end(), stale),
      partial_sightings_.end());
  for (std::size_t j = 0; j < clusters.size(); ++j) {
    if (!cluster_used[j] && !clusters[j].whole && partial_sightings_.size() < kMaxSightings) {
      partial_sightings_.push_back({clusters[j].centre, stamp});
    }
  }
  for (std::size_t j = 0; j < clusters.size(); ++j) {
    if (cluster_used[j] || !clusters[j].whole) continue;
    Track t;
    t.id = next_id_++;
    t.position = clusters[j].centre;
    t.radius = std::max(options_.min_radius_m, clusters[j].radius + options_.radius_margin_m);
    t.stamp = t.last_seen = stamp;
    t.updates = 1;
    t.first_seen = clusters[j].centre;
    t.trail.push_back(clusters[j].centre);
    tracks_.push_back(t);
  }
}

bool ObstacleTracker::Within(const Track& t, const Eigen::Vector2d& p,
                             const Eigen::Vector2d& centre) const {
  return (p - centre).norm() <= t.radius + options_.vacated_margin_m + kSightingSlackM;
}

void ObstacleTracker::AddTrailPoint(Track& t, const Eigen::Vector2d& p) const {
  for (const Eigen::Vector2d& q : t.trail) {
    if ((p - q).norm() < options_.trail_spacing_m) return;
  }
  t.trail.push_back(p);
}

void ObstacleTracker::AdoptPartialSightings(Track& t, Time stamp) {
  // A sighting is this track's when the track, walked back at its velocity to the sighting's
  // time, was within the gate of it.
  auto mine = [&](const Sighting& o) {
    return Within(t, o.centre, t.position - ToSeconds(stamp - o.stamp) * t.velocity);
  };
  auto kept = partial_sightings_.begin();
  for (const Sighting& o : partial_sightings_) {
    if (mine(o)) {
      AddTrailPoint(t, o.centre);
    } else {
      *kept++ = o;
    }
  }
  partial_sightings_.erase(kept, partial_sightings_.end());
}

std::vector<MovingObstacle> ObstacleTracker::Moving() const {
  std::vector<MovingObstacle> out;
  for (const Track& t : tracks_) {
    if (t.updates < options_.confirm_updates || t.velocity.norm() < options_.moving_speed) continue;
    out.push_back({t.position, t.velocity, t.radius, t.stamp});
  }
  return out;
}

std::vector<VacatedDisc> ObstacleTracker::TakeVacated() {
  std::vector<VacatedDisc> out;
  for (Track& t : tracks_) {
    if (t.updates < options_.confirm_updates ||
        (t.position - t.first_seen).norm() < options_.min_walk_m) {
      continue;
    }
    // The person's disc at its position no longer overlaps a disc of the same size there.
    const double clear = 2.0 * t.radius + options_.vacated_margin_m;
    auto kept = t.trail.begin();
    for (const Eigen::Vector2d& p : t.trail) {
      if ((p - t.position).norm() > clear) {
        out.push_back({p, t.radius + options_.vacated_margin_m});
      } else {
        *kept++ = p;
      }
    }
    t.trail.erase(kept, t.trail.end());
  }
  return out;
}

}  // namespace autochair::nav::perception
