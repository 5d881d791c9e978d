// Suite `perception`: the low-level pipeline on simulated frames. Renders N frames along a
// seeded random walk through a world (the simulator's Kinect v2 model, people walking), runs
// our pipeline at the default settings and at full resolution, the stock-PCL reference
// pipeline and the OctoMap memory on the same frames, and scores our 2D cells against the
// camera's per-pixel ground truth.
#include <chrono>
#include <random>

#include "hw/sim/bundled_worlds.h"
#include "hw/sim/camera/depth_camera.h"
#include "hw/sim/collision.h"
#include "hw/sim/scene.h"
#include "nav/perception/obstacle_memory.h"
#include "nav/perception/perception_pipeline.h"
#include "nav/perception/reference_pipeline.h"
#include "tests/bench/bench_suite.h"
#include "tests/nav/perception/sim_truth.h"

namespace autochair::bench {
namespace {

using nav::perception::PerceptionOptions;
using nav::perception::testing::SimTruthCells;

double MsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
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
  nav::perception::testing::SimScore score;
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
    const Eigen::Isometry3f odom_T_base = nav::ToIsometry3(pose).cast<float>();
    start = std::chrono::steady_clock::now();
    memory.Insert(result->cloud, odom_T_base,
                  cam.mount.base_T_camera().translation().cast<float>());
    octo_ms.push_back(MsSince(start));

    // Truth out to the full range: scoring keeps cells within 4 m of the chair, and detections
    // near that edge come from pixels up to 4.5 m deep.
    score.Add(*result, SimTruthCells(f, cam.mount, options, options.max_range), options.cell_size);
  }

  BenchReport report;
  report.Add("median_ms", Median(ours_ms));
  report.Add("p99_ms", Percentile(ours_ms, 99));
  report.Add("reference_median_ms", Median(ref_ms));
  report.Add("speedup_vs_reference", Median(ref_ms) / std::max(1e-9, Median(ours_ms)));
  report.Add("fullres_median_ms", Median(full_ms));
  report.Add("octomap_median_ms", Median(octo_ms));
  report.Add("obstacle_recall", score.obstacle_recall());
  report.Add("obstacle_precision", score.obstacle_precision());
  report.Add("dropoff_recall", score.dropoff_recall());
  report.Add("ground_false_obstacle_rate", score.ground_false_obstacle_rate());
  report.Add("frames", *frames);
  report.Add("dropoff_truth_cells", score.drop_n);  // 0: no drop-off was in view (recall reads 1)
  report.Add("failed_frames", static_cast<double>(failures));
  report.cases.push_back({{"world", world->name},
                          {"dropoff_truth_cells", score.drop_n},
                          {"obstacle_truth_cells", score.recall_n},
                          {"ground_truth_cells", score.ground_n}});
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
