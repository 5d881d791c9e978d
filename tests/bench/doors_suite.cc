// Suite `doors`: the door trials of the world format in lockstep simulation, with no map: the
// camera, perception, door detector, traversal and safety gate all real, judged by the
// simulator's truth. The paper's Table 1 per door, and totals.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "hw/sim/bundled_worlds.h"
#include "tests/bench/bench_suite.h"
#include "tests/bench/door_trials.h"

namespace autochair::bench {
namespace {

struct DoorCase {
  std::string door;
  double true_width = 0;
  int tests = 0, detected = 0, traversed = 0;
  std::vector<double> widths, distances;
};

double Mean(const std::vector<double>& v) {
  double sum = 0;
  for (double x : v) sum += x;
  return v.empty() ? 0.0 : sum / static_cast<double>(v.size());
}

double Std(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  const double m = Mean(v);
  double sum = 0;
  for (double x : v) sum += (x - m) * (x - m);
  return std::sqrt(sum / static_cast<double>(v.size() - 1));
}

nav::Result<BenchReport> RunDoorsSuite(const BenchContext& ctx) {
  auto per_side = ctx.GetNumber("trials-per-side", 5, 1, 5);
  if (!per_side.ok()) return per_side.status();
  std::vector<std::string> worlds = ctx.GetAll("world");
  if (worlds.empty()) worlds.push_back("doors");
  const bool trace = ctx.Get("trace", "no") == "yes";
  const auto wall_start = std::chrono::steady_clock::now();

  std::vector<DoorCase> cases;
  std::vector<double> width_errors, detect_ms, clearances;
  int trials = 0, detected = 0, traversed = 0, collisions = 0, skipped_total = 0;
  for (const std::string& name : worlds) {
    auto world = hw::sim::LoadWorld(name);
    if (!world.ok()) return world.status();
    int skipped = 0;
    const auto list = DoorTrials(*world, ctx.config.chair, static_cast<int>(*per_side), &skipped);
    skipped_total += skipped;
    std::map<int, std::size_t> case_of;
    for (const DoorTrial& t : list) {
      if (!case_of.count(t.door_index)) {
        case_of[t.door_index] = cases.size();
        DoorCase c;
        c.door = world->name + "/" + t.door;
        c.true_width = world->doors[static_cast<std::size_t>(t.door_index)].width();
        cases.push_back(c);
      }
      DoorCase& c = cases[case_of[t.door_index]];
      const DoorTrialResult r =
          RunDoorTrial(ctx.config, name, *world, t, static_cast<int>(ctx.seed) + trials);
      ++trials;
      ++c.tests;
      if (r.detected) {
        ++detected;
        ++c.detected;
        c.widths.push_back(r.perceived_width_m);
        c.distances.push_back(r.first_distance_m);
        width_errors.push_back(r.perceived_width_m - c.true_width);
      }
      if (r.traversed) {
        ++traversed;
        ++c.traversed;
        clearances.push_back(r.min_side_clearance_m);
      }
      if (r.contact) ++collisions;
      detect_ms.insert(detect_ms.end(), r.detect_ms.begin(), r.detect_ms.end());
      if (trace) {
        std::fprintf(stderr, "%s start (%.2f %.2f %.2f): %s%s (%s), width %.3f, %.1f s\n",
                     c.door.c_str(), t.start.x(), t.start.y(), t.start.yaw(),
                     r.traversed ? "through" : "NOT through", r.contact ? " CONTACT" : "",
                     r.outcome.c_str(), r.perceived_width_m, r.time_s);
        for (const std::string& l : r.log) std::fprintf(stderr, "    %s\n", l.c_str());
      }
    }
  }

  BenchReport report;
  std::ostringstream table;
  char line[256];
  std::snprintf(line, sizeof line, "%-28s %5s %9s %9s %9s %9s %7s %7s %7s\n", "door", "tests",
                "detect", "traverse", "width", "true", "std", "max_d", "min_d");
  table << line;
  for (const DoorCase& c : cases) {
    const double dmax =
        c.distances.empty() ? 0 : *std::max_element(c.distances.begin(), c.distances.end());
    const double dmin =
        c.distances.empty() ? 0 : *std::min_element(c.distances.begin(), c.distances.end());
    std::snprintf(line, sizeof line, "%-28s %5d %8.0f%% %8.0f%% %9.3f %9.3f %7.3f %7.2f %7.2f\n",
                  c.door.c_str(), c.tests, 100.0 * c.detected / std::max(1, c.tests),
                  100.0 * c.traversed / std::max(1, c.tests), Mean(c.widths), c.true_width,
                  Std(c.widths), dmax, dmin);
    table << line;
    report.cases.push_back(
        {{"door", c.door},
         {"tests", c.tests},
         {"detection_rate", static_cast<double>(c.detected) / std::max(1, c.tests)},
         {"traversal_rate", static_cast<double>(c.traversed) / std::max(1, c.tests)},
         {"perceived_width_mean_m", Mean(c.widths)},
         {"true_width_m", c.true_width},
         {"width_std_m", Std(c.widths)},
         {"max_distance_m", dmax},
         {"min_distance_m", dmin}});
  }
  if (skipped_total > 0) table << skipped_total << " generated starts touched something: skipped\n";
  report.table = table.str();
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const double n = std::max(1, trials);
  report.Add("trials", trials);
  report.Add("detection_rate", detected / n);
  report.Add("traversal_rate", traversed / n);
  report.Add("collisions", collisions);
  report.Add("width_error_mean_m", Mean(width_errors));
  report.Add("width_error_std_m", Std(width_errors));
  report.Add("detect_ms_median", Median(detect_ms));
  report.Add("min_side_clearance_m",
             clearances.empty() ? 0.0 : *std::min_element(clearances.begin(), clearances.end()));
  report.Add("wall_s", wall_s);
  report.Add("skipped_starts", skipped_total);
  return report;
}

}  // namespace

SuiteInfo DoorsSuite() {
  return {"doors",
          "door trials in lockstep simulation with no map: detection, traversal, Table 1",
          {{"world", "bundled world name or world file, repeatable (default: doors)"},
           {"trials-per-side", "generated starts per side of each door, 1-5 (default 5)"},
           {"trace", "yes: print each trial's outcome (default no)"}},
          RunDoorsSuite};
}

}  // namespace autochair::bench
