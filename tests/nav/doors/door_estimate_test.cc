#include "nav/doors/door_estimate.h"

#include <gtest/gtest.h>

namespace autochair::nav::doors {
namespace {

DoorSighting Seen(double lx, double rx, double y, double confidence = 0.8) {
  return {{lx, y}, {rx, y}, confidence, TimeFromSeconds(1.0)};
}

TEST(DoorEstimateTest, AveragesSightingsOfTheSameOpening) {
  DoorEstimate e;
  EXPECT_FALSE(e.valid());
  EXPECT_TRUE(e.Add(Seen(0.00, 0.90, 2.0)));
  EXPECT_TRUE(e.Add(Seen(0.02, 0.92, 2.02)));
  EXPECT_EQ(e.sightings(), 2);
  EXPECT_NEAR(e.centre().x(), 0.46, 1e-9);
  EXPECT_NEAR(e.width(), 0.90, 1e-9);
}

TEST(DoorEstimateTest, EdgesSeenFromTheOtherSideAreMatchedByPosition) {
  DoorEstimate e;
  e.Add(Seen(0.0, 0.9, 2.0));
  EXPECT_TRUE(e.Add({{0.9, 2.0}, {0.0, 2.0}, 0.8, TimeFromSeconds(2.0)}));  // swapped
  EXPECT_NEAR(e.width(), 0.9, 1e-9);
  EXPECT_NEAR(e.left().x(), 0.0, 1e-9);
}

TEST(DoorEstimateTest, RefusesAnotherOpening) {
  DoorEstimate e;
  e.Add(Seen(0.0, 0.9, 2.0));
  EXPECT_FALSE(e.Add(Seen(3.0, 3.9, 2.0)));  // the next door along
  EXPECT_FALSE(e.Add(Seen(0.0, 1.5, 2.0)));  // a much wider gap around it
  EXPECT_EQ(e.sightings(), 1);
}

TEST(DoorEstimateTest, TheAxisPointsAwayFromTheChair) {
  DoorEstimate e;
  e.Add(Seen(0.0, 0.9, 2.0));
  EXPECT_NEAR(e.AxisFrom({0.45, 0.0}).y(), 1.0, 1e-9);
  EXPECT_NEAR(e.AxisFrom({0.45, 4.0}).y(), -1.0, 1e-9);
}

// Sightings along a leaning leaf carry a tilted axis: the estimate keeps it (whichever sense each
// sighting gives it) and the narrower straight passage across it.
TEST(DoorEstimateTest, KeepsTheSightingsAxisAndPassage) {
  DoorEstimate e;
  DoorSighting s = Seen(0.0, 1.2, 2.0);
  s.axis = Eigen::Vector2d(std::sqrt(0.5), std::sqrt(0.5));
  s.passage_width = 0.85;
  e.Add(s);
  s.axis = -s.axis;
  s.passage_width = 0.83;
  EXPECT_TRUE(e.Add(s));
  const Eigen::Vector2d axis = e.AxisFrom({0.6, 0.0});
  EXPECT_NEAR(axis.x(), std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(axis.y(), std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(e.AxisFrom({0.6, 4.0}).y(), -std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(e.passage_width(), 0.84, 1e-9);
  EXPECT_NEAR(e.width(), 1.2, 1e-9);
}

TEST(DoorEstimateTest, WithoutAnAxisThePassageIsSquareAndAsWideAsTheDoor) {
  DoorEstimate e;
  e.Add(Seen(0.0, 0.9, 2.0));
  EXPECT_NEAR(e.passage_width(), 0.9, 1e-9);
  EXPECT_NEAR(e.AxisFrom({0.45, 0.0}).x(), 0.0, 1e-9);
}

}  // namespace
}  // namespace autochair::nav::doors
