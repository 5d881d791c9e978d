#include "nav/doors/door_validation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace autochair::nav::doors {
namespace {

// A 0.9 m opening in the wall x = 2 (normal toward the origin), from y = +0.45 (left) to -0.45.
DoorCandidate Opening() {
  DoorCandidate c;
  c.line = WallLine{Eigen::Vector2f(-1, 0), -2.0f};  // t = Along = -y
  c.t_left = -0.45f;
  c.t_right = 0.45f;
  c.support_left = c.support_right = 40;
  return c;
}

std::vector<Eigen::Vector3f> Column(float x, float y, float z0, float z1) {
  std::vector<Eigen::Vector3f> points;
  const int n = static_cast<int>(std::lround((z1 - z0) / 0.02f));
  for (int i = 0; i < n; ++i) points.emplace_back(x, y, z0 + 0.02f * i);
  return points;
}

TEST(DoorValidationTest, EmptyOpeningOfTheRightWidthIsADoor) {
  const DoorCandidate c = Opening();
  EXPECT_FLOAT_EQ(c.line.Along(Eigen::Vector2f(2, 0.45f)), -0.45f);
  const OpeningCounts counts = CountOpening(c, {}, Eigen::Vector2f::Zero(), DoorOptions{});
  const Validation v = ValidateCandidate(c, counts, 0.76f, DoorOptions{});
  EXPECT_EQ(v.verdict, Verdict::kDoor);
  EXPECT_FLOAT_EQ(v.confidence, 1.0f);
  EXPECT_EQ(ValidateCandidate(c, counts, 0.95f, DoorOptions{}).verdict, Verdict::kTooNarrow);
}

TEST(DoorValidationTest, CountsStrayHeaderAndOccludingPoints) {
  std::vector<Eigen::Vector3f> points = Column(2.0f, 0.0f, 0.1f, 1.0f);  // in the opening
  for (const Eigen::Vector3f& p : Column(2.05f, 0.1f, 1.2f, 1.44f)) points.push_back(p);
  for (const Eigen::Vector3f& p : Column(1.0f, 0.0f, 0.6f, 1.2f)) points.push_back(p);
  for (const Eigen::Vector3f& p : Column(1.0f, 1.0f, 0.6f, 1.2f)) points.push_back(p);  // aside
  for (const Eigen::Vector3f& p : Column(2.0f, 0.0f, 1.5f, 2.0f)) points.push_back(p);  // high
  const OpeningCounts counts =
      CountOpening(Opening(), points, Eigen::Vector2f::Zero(), DoorOptions{});
  EXPECT_EQ(counts.stray, 45);
  EXPECT_EQ(counts.header, 12);
  EXPECT_EQ(counts.occluders, 30);
}

TEST(DoorValidationTest, VerdictFollowsTheFirstFailedCheck) {
  const DoorCandidate c = Opening();
  const DoorOptions o;
  EXPECT_EQ(ValidateCandidate(c, {0, 0, 16}, 0.76f, o).verdict, Verdict::kOccluded);
  EXPECT_EQ(ValidateCandidate(c, {16, 16, 0}, 0.76f, o).verdict, Verdict::kBlocked);
  EXPECT_EQ(ValidateCandidate(c, {0, 16, 0}, 0.76f, o).verdict, Verdict::kLowHeader);
  EXPECT_EQ(ValidateCandidate(c, {0, 16, 0}, 0.95f, o).verdict, Verdict::kLowHeader);
  const Validation some = ValidateCandidate(c, {5, 0, 0}, 0.76f, o);
  EXPECT_EQ(some.verdict, Verdict::kDoor);
  EXPECT_LT(some.confidence, 1.0f);
  EXPECT_EQ(VerdictCode(Verdict::kLowHeader), "low_header");
  EXPECT_EQ(VerdictCode(Verdict::kOccluded), "no_door");
}

}  // namespace
}  // namespace autochair::nav::doors
