#include "server/config/config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

namespace autochair::server {
namespace {

using ::testing::HasSubstr;

TEST(ConfigTest, DefaultsAreThePapersRatesAndTheSimulatedChair) {
  auto c = ParseConfig("{}", "x.json");
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c->runtime.control_hz, 10.0);
  EXPECT_EQ(c->runtime.map_update_hz, 1.0);
  EXPECT_EQ(c->server.http.port, 8080);
  EXPECT_EQ(c->sim.world, "office");
}

TEST(ConfigTest, PrintedConfigIsAValidConfig) {
  auto c = ParseConfig(R"({"runtime": {"control_hz": 20}})", "x.json");
  ASSERT_TRUE(c.ok());
  const std::string printed = ConfigToJson(*c);
  auto back = ParseConfig(printed, "printed");
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->runtime.control_hz, 20.0);
  EXPECT_EQ(ConfigToJson(*back), printed);
}

TEST(ConfigTest, BadCombinationNamesTheSection) {
  auto c = ParseConfig(R"({"runtime": {"control_hz": 2, "map_update_hz": 5}})", "x.json");
  ASSERT_FALSE(c.ok());
  EXPECT_THAT(c.status().message(), HasSubstr("x.json: runtime: map_update_hz must not exceed"));
}

TEST(ConfigTest, MissingFileIsAnErrorNamingIt) {
  auto c = LoadConfigFile("/nonexistent/autochair.json");
  ASSERT_FALSE(c.ok());
  EXPECT_THAT(c.status().message(), HasSubstr("cannot read config '/nonexistent/autochair.json'"));
}

TEST(ConfigTest, OverridesApplyOnTopOfTheFile) {
  const std::string path = ::testing::TempDir() + "/config_test.json";
  {
    std::ofstream out(path);
    out << R"({"server": {"http": {"port": 9000}, "data_dir": "/tmp/x"}})";
  }
  auto c = LoadConfig(path, {{"server", {{"http", {{"port", 9001}}}}}});
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  EXPECT_EQ(c->server.http.port, 9001);
  EXPECT_EQ(c->server.data_dir, "/tmp/x");

  auto bad = LoadConfig(path, {{"server", {{"http", {{"port", 70000}}}}}});
  ASSERT_FALSE(bad.ok());
  EXPECT_THAT(bad.status().message(), HasSubstr("command line: server.http.port: 70000"));
  std::remove(path.c_str());
}

}  // namespace
}  // namespace autochair::server
