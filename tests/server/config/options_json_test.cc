#include "server/config/options_json.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace autochair::server {
namespace {

using ::testing::HasSubstr;

struct InnerOptions {
  double gain = 1.0;
  template <class V>
  void VisitFields(V& v) {
    v.Field("gain", gain, "controller gain", nav::Range{0.0, 10.0});
  }
};

struct TestOptions {
  int decimation = 4;
  bool enabled = true;
  std::string mode = "fast";
  std::vector<std::array<double, 2>> polygon = {{0, 0}, {1, 0}, {0, 1}};
  InnerOptions inner;
  double low = 0.1;
  double high = 0.9;

  template <class V>
  void VisitFields(V& v) {
    v.OneOf("decimation", decimation, "image decimation", {1, 2, 4});
    v.Field("enabled", enabled, "on or off");
    v.OneOf("mode", mode, "speed mode", {"fast", "slow"});
    v.Field("polygon", polygon, "a footprint");
    v.Section("inner", inner, "nested");
    v.Field("low", low, "low threshold", nav::Range{0, 1});
    v.Field("high", high, "high threshold", nav::Range{0, 1});
  }
  nav::Status Validate() const {
    if (low >= high) return nav::Status::Error("invalid_config", "low must be below high");
    return nav::Status::Ok();
  }
};

nav::Status Parse(const std::string& text, TestOptions& o) {
  return ParseOptions(text, "test.json", o);
}

TEST(OptionsJsonTest, AbsentKeysKeepDefaults) {
  TestOptions o;
  ASSERT_TRUE(Parse("{}", o).ok());
  EXPECT_EQ(o.decimation, 4);
  EXPECT_EQ(o.mode, "fast");
}

TEST(OptionsJsonTest, ReadsEveryKind) {
  TestOptions o;
  const auto s = Parse(R"({"decimation": 2, "enabled": false, "mode": "slow",
      "polygon": [[0, 0], [2, 0], [2, 2]], "inner": {"gain": 3.5}})",
                       o);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(o.decimation, 2);
  EXPECT_FALSE(o.enabled);
  EXPECT_EQ(o.mode, "slow");
  EXPECT_EQ(o.polygon[1][0], 2.0);
  EXPECT_EQ(o.inner.gain, 3.5);
}

TEST(OptionsJsonTest, UnknownKeysNameTheirPath) {
  TestOptions o;
  const auto s = Parse(R"({"inner": {"gian": 2}})", o);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("test.json: inner.gian: unknown key"));
  EXPECT_THAT(s.message(), HasSubstr("gain"));
}

TEST(OptionsJsonTest, WrongTypesAndRangesAreErrors) {
  TestOptions o;
  EXPECT_THAT(Parse(R"({"inner": {"gain": "high"}})", o).message(),
              HasSubstr("inner.gain: expected a number"));
  EXPECT_THAT(Parse(R"({"inner": {"gain": 11}})", o).message(),
              HasSubstr("inner.gain: 11 is outside [0, 10]"));
  EXPECT_THAT(Parse(R"({"decimation": 3})", o).message(),
              HasSubstr("decimation: 3 is not one of 1, 2, 4"));
  EXPECT_THAT(Parse(R"({"decimation": 2.5})", o).message(),
              HasSubstr("decimation: expected an integer"));
  EXPECT_THAT(Parse(R"({"mode": "warp"})", o).message(), HasSubstr("\"warp\" is not one of"));
  EXPECT_THAT(Parse(R"({"polygon": [[0, 0], [1]]})", o).message(),
              HasSubstr("polygon: expected an array of [x, y]"));
  EXPECT_THAT(Parse(R"({"inner": 5})", o).message(), HasSubstr("inner: expected an object"));
  EXPECT_THAT(Parse(R"([1, 2])", o).message(), HasSubstr("test.json: expected an object"));
}

TEST(OptionsJsonTest, ValidateChecksCombinations) {
  TestOptions o;
  const auto s = Parse(R"({"low": 0.5, "high": 0.4})", o);
  EXPECT_THAT(s.message(), HasSubstr("test.json: low must be below high"));
}

TEST(OptionsJsonTest, MalformedJsonSaysWhere) {
  TestOptions o;
  const auto s = Parse("{\"decimation\": 2,,}", o);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("test.json: not valid JSON near byte"));
}

// Found by tests/fuzz (config, corpus/config/crash-number-overflow): a number too large for a
// double is the library's out_of_range, not a parse_error; it escaped and ended autochaird.
TEST(OptionsJsonTest, NumberTooLargeIsMalformedJson) {
  TestOptions o;
  nav::Status s;
  ASSERT_NO_THROW(s = Parse("{\"decimation\": 1e9999}", o));
  EXPECT_EQ(s.code(), "invalid_json");
  EXPECT_THAT(s.message(),
              HasSubstr("test.json: not valid JSON: number overflow parsing '1e9999'"));
}

TEST(OptionsJsonTest, WriterEmitsEveryFieldAndRoundTrips) {
  TestOptions o;
  o.inner.gain = 2.0;
  const nlohmann::json j = JsonOptionsWriter::Write(o);
  EXPECT_EQ(j["inner"]["gain"], 2.0);
  EXPECT_EQ(j["decimation"], 4);
  TestOptions back;
  ASSERT_TRUE(Parse(j.dump(), back).ok());
  EXPECT_EQ(back.inner.gain, 2.0);
  EXPECT_EQ(back.polygon, o.polygon);
}

}  // namespace
}  // namespace autochair::server
