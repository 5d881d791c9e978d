#include "nav/core/status.h"

#include <gtest/gtest.h>

#include <memory>

namespace autochair::nav {
namespace {

Result<int> ParsePositive(int v) {
  if (v <= 0) return Status::Error("not_positive", std::to_string(v) + " is not positive");
  return v;
}

TEST(StatusTest, OkAndError) {
  EXPECT_TRUE(Status::Ok().ok());
  const Status e = Status::Error("goal_occupied", "the goal is inside a wall");
  EXPECT_FALSE(e.ok());
  EXPECT_EQ(e.code(), "goal_occupied");
  EXPECT_EQ(e.ToString(), "goal_occupied: the goal is inside a wall");
}

TEST(StatusTest, ResultHoldsAValueOrAStatus) {
  const auto good = ParsePositive(3);
  ASSERT_TRUE(good.ok());
  EXPECT_EQ(*good, 3);
  EXPECT_TRUE(good.status().ok());
  const auto bad = ParsePositive(-1);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), "not_positive");
}

TEST(StatusTest, ResultMovesOutMoveOnlyValues) {
  Result<std::unique_ptr<int>> r(std::make_unique<int>(7));
  std::unique_ptr<int> p = std::move(r).value();
  EXPECT_EQ(*p, 7);
}

}  // namespace
}  // namespace autochair::nav
