#pragma once

#include <Eigen/Core>
#include <vector>

#include "nav/core/moving_obstacle.h"
#include "nav/core/options.h"
#include "nav/core/pose2.h"
#include "nav/core/time.h"
#include "nav/perception/perception_types.h"

namespace autochair::nav::perception {

// Following what moves among the 2D obstacles: each frame's points (those the map does not
// explain) are clustered; clusters of a person's size are matched to tracks by nearest
// predicted position, and an alpha-beta filter estimates each track's velocity. A track the
// camera no longer sees (a person walking out of view, behind the chair) is predicted on for
// coast_s; one that should be in view but is not is dropped.
struct TrackerOptions {
  double cluster_gap_m = 0.15;      // points closer than this (grid cells) join one cluster, m
  int min_cluster_points = 3;       // smaller clusters are noise
  double max_cluster_size_m = 1.2;  // larger ones are structure (walls, furniture), m
  double gate_m = 0.7;              // a cluster this close to a track's prediction updates it, m
  double position_gain = 0.5;       // alpha: how far each update moves the position, 0..1
  double velocity_gain = 0.25;      // beta: how far each update moves the velocity, 0..1
  double max_speed = 2.5;           // faster estimates are clamped (nobody runs indoors), m/s
  double coast_s = 3.0;             // unseen tracks are predicted this long, then dropped, s
  double moving_speed = 0.3;        // a track this fast is a moving obstacle, m/s
  int confirm_updates = 4;          // ... once it has been seen this many times
  double min_radius_m = 0.2;        // a moving obstacle's disc is at least this big, m
  double radius_margin_m = 0.05;    // added to a cluster's half extent, m
  double view_margin_m = 0.5;       // in view: this much nearer than the scan's range there, m
  // A cluster seen only in part (cut by the edge of the view, or by something nearer in front
  // of one end) has a centre that moves as the view moves: the stub of a wall beside a door,
  // a leaf seen past its frame. It neither starts nor updates a track (a track that matches it
  // is kept as it was). A cluster is partial when one of the partial_bins scan bins beyond
  // either of its ends is unknown or reads nearer than that end by partial_margin_m.
  int partial_bins = 2;
  double partial_margin_m = 0.2;  // m
  // Where a walking person has been and left is free (their trail): the obstacle memory forgets
  // it. A trail point is kept every trail_spacing_m; it is vacated once the person is two radii
  // plus vacated_margin_m away, and only for tracks that have walked min_walk_m from where they
  // were first seen (so a still object's jittering track never erases it).
  double trail_spacing_m = 0.1;    // m
  double vacated_margin_m = 0.05;  // added to the disc forgotten around a trail point, m
  double min_walk_m = 0.5;         // m

  template <class V>
  void VisitFields(V& v) {
    v.Field("cluster_gap_m", cluster_gap_m, "points closer than this form one cluster, m",
            Range{0.02, 1.0});
    v.Field("min_cluster_points", min_cluster_points, "smallest cluster tracked", Range{1, 1000});
    v.Field("max_cluster_size_m", max_cluster_size_m, "largest cluster tracked, m",
            Range{0.1, 5.0});
    v.Field("gate_m", gate_m, "association distance to a track's prediction, m", Range{0.05, 3});
    v.Field("position_gain", position_gain, "alpha-beta filter position gain", Range{0.01, 1});
    v.Field("velocity_gain", velocity_gain, "alpha-beta filter velocity gain", Range{0.0, 1});
    v.Field("max_speed", max_speed, "fastest tracked speed, m/s", Range{0.1, 10});
    v.Field("coast_s", coast_s, "unseen tracks are predicted this long, s", Range{0, 30});
    v.Field("moving_speed", moving_speed, "a track this fast is moving, m/s", Range{0.01, 5});
    v.Field("confirm_updates", confirm_updates, "updates before a track counts", Range{1, 100});
    v.Field("min_radius_m", min_radius_m, "smallest moving obstacle disc, m", Range{0.01, 2});
    v.Field("radius_margin_m", radius_margin_m, "added to a cluster's half extent, m", Range{0, 1});
    v.Field("view_margin_m", view_margin_m,
            "a track this far inside the scan's range is in view, m", Range{0, 5});
    v.Field("partial_bins", partial_bins,
            "scan bins beyond a cluster's ends that must be seen past for it to count whole",
            Range{0, 20});
    v.Field("partial_margin_m", partial_margin_m,
            "a bin beyond an end this much nearer occludes the cluster, m", Range{0, 5});
    v.Field("trail_spacing_m", trail_spacing_m, "spacing of a walking track's trail points, m",
            Range{0.02, 1});
    v.Field("vacated_margin_m", vacated_margin_m,
            "added to the radius forgotten around a vacated trail point, m", Range{0, 0.5});
    v.Field("min_walk_m", min_walk_m, "a track must walk this far before its trail is freed, m",
            Range{0, 10});
  }
};

struct Track {
  int id = 0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // at `stamp`, map frame, m
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  // m/s
  double radius = 0.0;                                 // m
  Time stamp{};                                        // of the last prediction or update
  Time last_seen{};                                    // of the last update
  int updates = 0;
  int misses = 0;  // frames in which it was in view and not seen
  Eigen::Vector2d first_seen = Eigen::Vector2d::Zero();  // the first cluster's centre, m
  std::vector<Eigen::Vector2d> trail;  // measured centres not yet vacated, oldest first, m
};

// A disc a walking person has left (map frame, m): free now, whatever was remembered there.
struct VacatedDisc {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0.0;
};

class ObstacleTracker {
 public:
  explicit ObstacleTracker(const TrackerOptions& options = {}) : options_(options) {}

  // One frame: `points` are its obstacle points in the map frame (those not explained by the
  // map); `sensor` the chair's map pose when it was taken and `scan` its scan (in the base
  // frame), which says where a missing track should have been seen.
  void Update(Time stamp, const std::vector<Eigen::Vector2d>& points, const Pose2& sensor,
              const LaserScan& scan);

  // The confirmed tracks moving at least moving_speed, as of their last update or prediction.
  std::vector<MovingObstacle> Moving() const;
  // The trail points walking tracks have left since the last call, each returned once.
  std::vector<VacatedDisc> TakeVacated();
  const std::vector<Track>& tracks() const { return tracks_; }
  void Clear() {
    tracks_.clear();
    partial_sightings_.clear();
  }

 private:
  struct Cluster {
    Eigen::Vector2d centre;
    double radius;
    bool whole;  // seen whole, not cut by the view's edge or by something nearer
  };
  std::vector<Cluster> Clusters(const std::vector<Eigen::Vector2d>& points, const Pose2& sensor,
                                const LaserScan& scan) const;
  // Whether a cluster whose points span scan bins [first_bin, last_bin], the end ones at
  // first_range and last_range (m), is seen whole.
  bool SeenWhole(const LaserScan& scan, int first_bin, double first_range, int last_bin,
                 double last_range) const;

  // Whether p (a partial sighting's centre) lies within the track's disc set at `centre`.
  bool Within(const Track& t, const Eigen::Vector2d& p, const Eigen::Vector2d& centre) const;
  // Adds p to the track's trail unless a trail point is within trail_spacing_m of it.
  void AddTrailPoint(Track& t, const Eigen::Vector2d& p) const;
  // Moves the partial sightings that were this track's (see Update) into its trail.
  void AdoptPartialSightings(Track& t, Time stamp);

  // A cluster seen only in part that matched no track, m.
  struct Sighting {
    Eigen::Vector2d centre;
    Time stamp;
  };
  static constexpr std::size_t kMaxSightings = 256;  // a bound for cluttered views

  TrackerOptions options_;
  std::vector<Track> tracks_;
  std::vector<Sighting> partial_sightings_;
  int next_id_ = 1;
};

}  // namespace autochair::nav::perception
