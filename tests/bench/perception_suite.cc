// Suite `perception`: the low-level pipeline on simulated frames. Renders N frames along a
// seeded random walk through a world (the simulator's Kinect v2 model, people walking), runs
// our pipeline at the default settings and at full resolution, the stock-PCL reference
// pipeline and the OctoMap memory on the same frames, and scores our 2D cells against the
// camera's per-pixel ground truth.
#include <chrono>
#include <random>
#include <unordered_map>

#include "hw/sim/bundled_worlds.h"
#include "hw/sim/camera/depth_camera.h"
#include "hw/sim/collision.h"
#include "hw/sim/scene.h"
#include "nav/perception/obstacle_memory.h"
#include "nav/perception/perception_pipeline.h"
#include "nav/perception/reference_pipeline.h"
#include "tests/bench/bench_suite.h"
#include "tests/nav/perception/scene_metrics.h"

namespace autochair::bench {
namespace {

using hw::sim::HitClass;
using nav::perception::PerceptionFrame;
using nav::perception::PerceptionOptions;

double MsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

// Ground truth of one frame in 2D cells of the base frame, from the camera's labels and
// noise-free depth: what the pipeline should have found within `max_depth` (m).
struct TruthCells {
  std::vector<Eigen::Vector2f> obstacles, dropoffs, ground;
};

TruthCells TruthOf(const hw::sim::SimCameraFrame& f, const nav::CameraMount& mount,
                   const PerceptionOptions& o, double max_depth) {
  const auto& k = f.frame.intrinsics;
  const Eigen::Isometry3d base_T_camera = mount.base_T_camera();
  // Per cell: bit 0 obstacle, bit 1 drop-off, bit 2 ground.
  std::unordered_map<std::int64_t, std::uint8_t> cells;
  const double cell = o.cell_size;
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * k.width + u;
      const double z = f.true_depth_m[i];
      if (z < o.min_range || z > max_depth) continue;
      const Eigen::Vector3d p =
          base_T_camera * Eigen::Vector3d((u - k.cx) / k.fx * z, (v - k.cy) / k.fy * z, z);
      std::uint8_t bit = 0;
      switch (f.labels[i]) {
        case HitClass::kFloor:
          bit = p.z() < -o.max_step_down ? 2 : (std::abs(p.z()) < 0.01 ? 4 : 0);
          break;
        case HitClass::kHoleSide:
          bit = 2;
          break;
        case HitClass::kWall:
        case HitClass::kDoorLeaf:
        case HitClass::kBox:
        case HitClass::kCylinder:
        case HitClass::kPerson:
          bit = (p.z() > 0.02 && p.z() < o.max_obstacle_height) ? 1 : 0;
          break;
        case HitClass::kNothing:
          break;
      }
      if (!bit) continue;
      const std::int64_t cx = static_cast<std::int64_t>(std::floor(p.x() / cell));
      const std::int64_t cy = static_cast<std::int64_t>(std::floor(p.y() / cell));
      cells[(cx << 32) ^ (cy & 0xffffffff)] |= bit;
    }
  }
  TruthCells t;
  for (const auto& [key, bits] : cells) {
    const float x = (static_cast<float>(key >> 32) + 0.5f) * static_cast<float>(cell);
    const float y = (static_cast<float>(static_cast<std::int32_t>(key & 0xffffffff)) + 0.5f) *
                    static_cast<float>(cell);
    if (bits & 1) t.obstacles.emplace_back(x, y);
    if (bits & 2) t.dropoffs.emplace_back(x, y);
    if ((bits & 4) && !(bits & 3)) t.ground.emplace_back(x, y);
  }
  return t;
}

// The next pose of the random walk: a short step forward with a random turn, or a turn in
// place when the step would bring the footprint within 15 cm of anything.
nav::Pose2 NextPose(const nav::Pose2& p, const hw::sim::Scene& scene, const nav::ChairModel& chair,
                    std::mt19937_64& rng) {
  std::uniform_real_distribution<double> turn(-0.3, 0.3);
  const nav::Pose2 step = p * nav::Pose2(0.15, 0.0, turn(rng));
  if (hw::sim::FootprintClearance(scene, {}, step, chair) > 0.15) return step;
  return p * nav::Pose2(0.0, 0.0, 0.6);
}

nav::Result<BenchReport> RunPerceptionSuite(const BenchContext& ctx) {
  auto frames = ctx.GetNumber("frames", 100, 1, 100000);
  if (!frames.ok()) return frames.status();
  auto world = hw::sim::LoadWorld(ctx.Get("world", ctx.config.sim.world));
  if (!world.ok()) return world.status();
  const hw::sim::Scene scene = hw::sim::BuildScene(*world);
  const auto& cam = ctx.config.sim.camera;
  const hw::sim::DepthCamera camera(scene, cam);
  const PerceptionOptions options = ctx.config.perception;
  PerceptionOptions fullres = options;
  fullres.decimation = 1;
  fullres.voxel_size = 0.025;
  const nav::perception::PerceptionPipeline ours(options, cam.intrinsics, cam.mount);
  const nav::perception::PerceptionPipeline ours_full(fullres, cam.intrinsics, cam.mount);
  if (!ours.status().ok()) return ours.status();
  nav::perception::ReferencePipeline reference(cam.intrinsics, cam.mount, options);
  nav::perception::ObstacleMemory memory(ctx.config.obstacle_memory);

  std::mt19937_64 rng(ctx.seed);
  // The walk restarts every kLegFrames frames from the next of the world's starts and goals,
  // so the frames cover the whole building (its rooms, doors and drop-offs), not one corridor.
  constexpr int kLegFrames = 20;
  std::vector<nav::Pose2> waypoints;
  for (const auto& s : world->starts) waypoints.push_back(s.pose);
  for (const auto& g : world->goals) waypoints.push_back(g.pose);
  if (waypoints.empty()) waypoints.push_back(nav::Pose2());
  nav::Pose2 pose = waypoints.front();
  std::vector<double> ours_ms, ref_ms, full_ms, octo_ms;
  double recall_hit = 0, recall_n = 0, precision_hit = 0, precision_n = 0;
  double drop_hit = 0, drop_n = 0, false_rate_sum = 0, ground_n = 0;
  std::size_t failures = 0;
  for (int i = 0; i < static_cast<int>(*frames); ++i) {
    pose = i % kLegFrames == 0 ? waypoints[(i / kLegFrames) % waypoints.size()]
                               : NextPose(pose, scene, ctx.config.chair, rng);
    const double t = 0.1 * i;
    const std::vector<hw::sim::SolidCylinder> people = hw::sim::PeopleAt(*world, t);
    const nav::Time stamp = nav::TimeFromSeconds(t);
    const hw::sim::SimCameraFrame f = camera.Render(pose, people, stamp, ctx.seed, i);

    auto start = std::chrono::steady_clock::now();
    auto result = ours.Process(f.frame, stamp);
    ours_ms.push_back(MsSince(start));
    start = std::chrono::steady_clock::now();
    auto full = ours_full.Process(f.frame, stamp);
    full_ms.push_back(MsSince(start));
    start = std::chrono::steady_clock::now();
    auto ref = reference.Process(f.frame);
    ref_ms.push_back(MsSince(start));
    if (!result.ok() || !full.ok() || !ref.ok()) {
      ++failures;
      continue;
    }
    Eigen::Isometry3f odom_T_base = Eigen::Isometry3f::Identity();
    odom_T_base.linear() =
        Eigen::AngleAxisf(static_cast<float>(pose.yaw()), Eigen::Vector3f::UnitZ()).matrix();
    odom_T_base.translation() = Eigen::Vector3f(pose.x(), pose.y(), 0.0f);
    start = std::chrono::steady_clock::now();
    memory.Insert(result->cloud, odom_T_base,
                  cam.mount.base_T_camera().translation().cast<float>());
    octo_ms.push_back(MsSince(start));

    // Truth out to the full range: scoring keeps cells within 4 m of the chair, and detections
    // near that edge come from pixels up to 4.5 m deep.
    const TruthCells truth = TruthOf(f, cam.mount, options, options.max_range);
    const double cell = options.cell_size;
    namespace pt = nav::perception::testing;
    const pt::CellScore obs = pt::ScoreCells(result->obstacle_cells, truth.obstacles, cell);
    recall_hit += obs.recall * obs.truth;
    recall_n += obs.truth;
    precision_hit += obs.precision * obs.detected;
    precision_n += obs.detected;
    std::vector<Eigen::Vector2f> blocked = result->obstacle_cells;
    blocked.insert(blocked.end(), result->dropoff_cells.begin(), result->dropoff_cells.end());
    const pt::CellScore drop = pt::ScoreCells(blocked, truth.dropoffs, cell);
    drop_hit += drop.recall * drop.truth;
    drop_n += drop.truth;
    std::vector<Eigen::Vector2f> truth_blocked = truth.obstacles;
    truth_blocked.insert(truth_blocked.end(), truth.dropoffs.begin(), truth.dropoffs.end());
    false_rate_sum += pt::GroundFalseObstacleRate(blocked, truth.ground, truth_blocked, cell) *
                      static_cast<double>(truth.ground.size());
    ground_n += static_cast<double>(truth.ground.size());
  }

  BenchReport report;
  report.Add("median_ms", Median(ours_ms));
  report.Add("p99_ms", Percentile(ours_ms, 99));
  report.Add("reference_median_ms", Median(ref_ms));
  report.Add("speedup_vs_reference", Median(ref_ms) / std::max(1e-9, Median(ours_ms)));
  report.Add("fullres_median_ms", Median(full_ms));
  report.Add("octomap_median_ms", Median(octo_ms));
  report.Add("obstacle_recall", recall_n > 0 ? recall_hit / recall_n : 1.0);
  report.Add("obstacle_precision", precision_n > 0 ? precision_hit / precision_n : 1.0);
  report.Add("dropoff_recall", drop_n > 0 ? drop_hit / drop_n : 1.0);
  report.Add("ground_false_obstacle_rate", ground_n > 0 ? false_rate_sum / ground_n : 0.0);
  report.Add("frames", *frames);
  report.Add("dropoff_truth_cells", drop_n);  // 0: no drop-off was in view (recall reads 1)
  report.Add("failed_frames", static_cast<double>(failures));
  report.cases.push_back({{"world", world->name},
                          {"dropoff_truth_cells", drop_n},
                          {"obstacle_truth_cells", recall_n},
                          {"ground_truth_cells", ground_n}});
  return report;
}

}  // namespace

SuiteInfo PerceptionSuite() {
  return {"perception",
          "depth frames to obstacles: ours vs stock PCL, full resolution, OctoMap, accuracy",
          {{"world", "bundled world name or world file (default: office)"},
           {"frames",
            "frames rendered along seeded random walks from the world's starts and "
            "goals (default 100)"}},
          RunPerceptionSuite};
}

}  // namespace autochair::bench
