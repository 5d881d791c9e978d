// Suite `runtime`: how fast the lockstep runner ticks an empty stack. It bounds every
// simulated-time benchmark from above and catches regressions in the tick overhead itself
// (command queue, snapshot publication).
#include <chrono>

#include "nav/core/clock.h"
#include "server/runtime/lockstep_runner.h"
#include "server/runtime/runtime.h"
#include "tests/bench/bench_suite.h"

namespace autochair::bench {
namespace {

nav::Result<BenchReport> RunRuntimeSuite(const BenchContext& ctx) {
  auto ticks = ctx.GetNumber("ticks", 200000, 1000, 1e9);
  if (!ticks.ok()) return ticks.status();
  auto reps = ctx.GetNumber("repetitions", 9, 1, 1000);
  if (!reps.ok()) return reps.status();

  std::vector<double> rates;
  for (int r = 0; r < static_cast<int>(*reps); ++r) {
    nav::ManualClock clock;
    server::Runtime runtime(ctx.config.runtime, clock);
    server::LockstepRunner runner(runtime, clock);
    const auto start = std::chrono::steady_clock::now();
    runner.RunTicks(static_cast<std::int64_t>(*ticks));
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    rates.push_back(*ticks / s);
  }
  BenchReport report;
  report.Add("ticks_per_s", Median(rates));
  return report;
}

}  // namespace

SuiteInfo RuntimeSuite() {
  return {"runtime",
          "lockstep runner ticking an empty stack (median of repetitions)",
          {{"ticks", "ticks per repetition (default 200000)"},
           {"repetitions", "repetitions, the median is reported (default 9)"}},
          RunRuntimeSuite};
}

}  // namespace autochair::bench
