#include "nav/core/option_ranges.h"

#include <gtest/gtest.h>

#include <limits>
#include <string>

namespace autochair::nav {
namespace {

struct Sample {
  double speed = 1.0;
  int samples = 5;
  bool flag = true;
  std::string name = "x";
  template <class V>
  void VisitFields(V& v) {
    v.Field("speed", speed, "m/s", Range{0.1, 2.0});
    v.Field("samples", samples, "count", Range{1, 10});
    v.Field("flag", flag, "a switch");
    v.OneOf("name", name, "a choice", {"x", "y"});
  }
};

TEST(OptionRangesTest, RefusesTheFirstNumberOutOfRangeOrNotFinite) {
  EXPECT_TRUE(CheckOptionRanges(Sample{}).ok());
  Sample s;
  s.samples = 11;
  EXPECT_NE(CheckOptionRanges(s).message().find("samples"), std::string::npos);
  s = Sample{};
  s.speed = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(CheckOptionRanges(s).code(), "invalid_config");
}

}  // namespace
}  // namespace autochair::nav
