#include "nav/slam/odometry_noise.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "nav/core/angle.h"

namespace autochair::nav::slam {
namespace {

struct Moments {
  double mean = 0, sd = 0;
};

Moments Of(const std::vector<double>& v) {
  Moments m;
  for (double x : v) m.mean += x;
  m.mean /= v.size();
  for (double x : v) m.sd += (x - m.mean) * (x - m.mean);
  m.sd = std::sqrt(m.sd / (v.size() - 1));
  return m;
}

constexpr int kSamples = 20000;

TEST(OdometryNoiseTest, StraightStepsHaveTheIssuesSigmasAndBias) {
  // 0.5 m straight steps: translation sigma 1 cm per axis, rotation sigma 0.5 deg, bias 0.15 deg.
  OdometryNoise noise({}, 7);
  std::vector<double> ex, ey, ea;
  for (int i = 0; i < kSamples; ++i) {
    const Pose2 n = noise.NoisyStep(Pose2(0.5, 0, 0));
    ex.push_back(n.x() - 0.5);
    ey.push_back(n.y());
    ea.push_back(RadToDeg(n.yaw()));
  }
  // With 20000 samples the standard error of a mean is sd / 141, of a sd about sd / 200.
  EXPECT_NEAR(Of(ex).mean, 0.0, 4 * 0.01 / 141);
  EXPECT_NEAR(Of(ex).sd, 0.01, 0.01 * 0.03);
  EXPECT_NEAR(Of(ey).sd, 0.01, 0.01 * 0.03);
  EXPECT_NEAR(Of(ea).mean, 0.15, 4 * 0.5 / 141);
  EXPECT_NEAR(Of(ea).sd, 0.5, 0.5 * 0.03);
}

TEST(OdometryNoiseTest, TurnsInPlaceGetTwoPercentOfTheTurn) {
  OdometryNoise noise({}, 11);
  std::vector<double> ea;
  for (int i = 0; i < kSamples; ++i) {
    const Pose2 n = noise.NoisyStep(Pose2(0, 0, std::numbers::pi / 2));
    EXPECT_EQ(n.x(), 0.0);  // no distance: no translation noise and no bias
    ea.push_back(n.yaw() - std::numbers::pi / 2);
  }
  EXPECT_NEAR(Of(ea).mean, 0.0, 4 * 0.0314 / 141);
  EXPECT_NEAR(Of(ea).sd, 0.02 * std::numbers::pi / 2, 0.02 * std::numbers::pi / 2 * 0.03);
}

TEST(OdometryNoiseTest, ATrajectoryDriftsByTheBias) {
  // 100 steps of 0.1 m straight ahead: the heading drifts by 0.3 deg/m * 10 m = 3 deg on
  // average over seeds.
  std::vector<Pose2> truth;
  for (int i = 0; i <= 100; ++i) truth.emplace_back(0.1 * i, 0, 0);
  std::vector<double> final_yaw;
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    final_yaw.push_back(RadToDeg(MakeNoisyOdometry(truth, {}, seed).back().yaw()));
  }
  // Per run: sum of 100 N(0, 0.1 deg) = N(0, 1 deg); the mean of 400 runs has sd 0.05 deg.
  EXPECT_NEAR(Of(final_yaw).mean, 3.0, 0.2);
  EXPECT_NEAR(Of(final_yaw).sd, 1.0, 0.15);
}

TEST(OdometryNoiseTest, TheSameSeedGivesTheSameOdometry) {
  std::vector<Pose2> truth = {Pose2(0, 0, 0), Pose2(1, 0, 0.3), Pose2(1.5, 0.5, 1.0)};
  const auto a = MakeNoisyOdometry(truth, {}, 42), b = MakeNoisyOdometry(truth, {}, 42);
  const auto c = MakeNoisyOdometry(truth, {}, 43);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_EQ(a.front(), truth.front());
}

TEST(OdometryNoiseTest, ZeroNoiseReproducesTheTruth) {
  OdometryNoiseOptions none;
  none.translation_sigma_per_m = none.rotation_sigma_deg_per_m = 0;
  none.rotation_sigma_per_rad = none.heading_bias_deg_per_m = 0;
  std::vector<Pose2> truth = {Pose2(1, 2, 0.1), Pose2(2, 2.5, 0.7), Pose2(2.2, 3.5, 2.0)};
  const auto odom = MakeNoisyOdometry(truth, none, 3);
  for (std::size_t i = 0; i < truth.size(); ++i) EXPECT_TRUE(IsNear(odom[i], truth[i], 1e-9, 1e-9));
}

TEST(OdometryNoiseTest, OptionsAreValidated) {
  EXPECT_TRUE(OdometryNoiseOptions{}.Validate().ok());
  OdometryNoiseOptions bad;
  bad.translation_sigma_per_m = -0.1;
  EXPECT_NE(bad.Validate().message().find("translation_sigma_per_m"), std::string::npos);
}

TEST(NormalRngTest, IsStandardNormal) {
  NormalRng rng(5);
  std::vector<double> v;
  int beyond2 = 0;
  for (int i = 0; i < 100000; ++i) {
    v.push_back(rng.Next());
    beyond2 += std::abs(v.back()) > 2;
  }
  EXPECT_NEAR(Of(v).mean, 0, 0.015);
  EXPECT_NEAR(Of(v).sd, 1, 0.01);
  EXPECT_NEAR(beyond2 / 100000.0, 0.0455, 0.003);
}

}  // namespace
}  // namespace autochair::nav::slam
