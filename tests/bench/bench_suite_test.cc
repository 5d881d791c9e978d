#include "tests/bench/bench_suite.h"

#include <gtest/gtest.h>

namespace autochair::bench {
namespace {

TEST(BenchSuiteTest, MedianAndPercentile) {
  EXPECT_EQ(Median({3, 1, 2}), 2);
  EXPECT_EQ(Median({4, 1, 2, 3}), 2.5);
  EXPECT_EQ(Median({}), 0);
  std::vector<double> v;
  for (int i = 1; i <= 100; ++i) v.push_back(i);
  EXPECT_EQ(Percentile(v, 99), 99);
  EXPECT_EQ(Percentile(v, 100), 100);
  EXPECT_EQ(Percentile({5}, 50), 5);
}

TEST(BenchSuiteTest, JsonHasTheDesignShape) {
  BenchReport r;
  r.Add("ticks_per_s", 123.0);
  r.cases.push_back({{"door", "A"}});
  const auto j = ReportToJson("runtime", r);
  EXPECT_EQ(j["suite"], "runtime");
  EXPECT_EQ(j["metrics"]["ticks_per_s"], 123.0);
  EXPECT_EQ(j["cases"][0]["door"], "A");
  EXPECT_EQ(j.size(), 3u);
}

TEST(BenchSuiteTest, NumberOptionsAreChecked) {
  BenchContext ctx;
  ctx.options["frames"] = {"abc"};
  EXPECT_FALSE(ctx.GetNumber("frames", 1, 0, 10).ok());
  ctx.options["frames"] = {"50"};
  EXPECT_FALSE(ctx.GetNumber("frames", 1, 0, 10).ok());
  EXPECT_EQ(*ctx.GetNumber("frames", 1, 0, 100), 50);
  EXPECT_EQ(*ctx.GetNumber("missing", 7, 0, 100), 7);
}

TEST(BenchSuiteTest, TheRuntimeSuiteMeasuresTicks) {
  BenchContext ctx;
  ctx.options["ticks"] = {"1000"};
  ctx.options["repetitions"] = {"1"};
  auto r = RuntimeSuite().run(ctx);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->metrics.size(), 1u);
  EXPECT_EQ(r->metrics[0].first, "ticks_per_s");
  EXPECT_GT(r->metrics[0].second, 0.0);
}

}  // namespace
}  // namespace autochair::bench
