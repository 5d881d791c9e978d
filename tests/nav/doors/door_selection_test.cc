#include "nav/doors/door_selection.h"

#include <gtest/gtest.h>

#include <numbers>

namespace autochair::nav::doors {
namespace {

Door MakeDoor(float x, float y, float width, float confidence) {
  Door d;
  d.centre = Eigen::Vector2f(x, y);
  d.left = d.centre + Eigen::Vector2f(0, width / 2);
  d.right = d.centre - Eigen::Vector2f(0, width / 2);
  d.width_m = width;
  d.normal = Eigen::Vector2f(-1, 0);
  d.confidence = confidence;
  return d;
}

TEST(DoorSelectionTest, MergeKeepsOneDoorPerOpeningNearestFirst) {
  const std::vector<Door> merged =
      MergeDoors({MakeDoor(3.0f, 0.0f, 0.9f, 0.8f), MakeDoor(3.02f, 0.05f, 0.86f, 0.8f),
                  MakeDoor(2.0f, 2.0f, 0.9f, 0.5f), MakeDoor(3.0f, 0.1f, 1.2f, 0.9f)},
                 Eigen::Vector2f::Zero());
  ASSERT_EQ(merged.size(), 2u);
  EXPECT_FLOAT_EQ(merged[0].width_m, 0.9f);  // (2, 2) is nearer than (3, 0.1)
  EXPECT_FLOAT_EQ(merged[1].width_m, 1.2f);  // most confident of the three at x = 3
  // On a tie of confidence the narrower, conservative measure stays.
  const std::vector<Door> tie =
      MergeDoors({MakeDoor(3.0f, 0.0f, 0.9f, 0.8f), MakeDoor(3.0f, 0.02f, 0.86f, 0.8f)},
                 Eigen::Vector2f::Zero());
  ASSERT_EQ(tie.size(), 1u);
  EXPECT_FLOAT_EQ(tie[0].width_m, 0.86f);
}

TEST(DoorSelectionTest, PickDoorPrefersTheNearestAhead) {
  const std::vector<Door> doors{MakeDoor(3.0f, 0.0f, 0.9f, 1.0f), MakeDoor(0.0f, 2.0f, 0.9f, 1.0f),
                                MakeDoor(-1.0f, 0.0f, 0.9f, 1.0f)};
  EXPECT_FLOAT_EQ(PickDoor(doors, Eigen::Vector2f::Zero())->centre.x(), -1.0f);
  EXPECT_FLOAT_EQ(PickDoor(doors, Eigen::Vector2f::Zero(), 0.0f)->centre.x(), 3.0f);
  const Result<Door> left =
      PickDoor(doors, Eigen::Vector2f::Zero(), static_cast<float>(std::numbers::pi / 2));
  EXPECT_FLOAT_EQ(left->centre.y(), 2.0f);
  EXPECT_EQ(PickDoor(doors, Eigen::Vector2f(0, 5), -0.5f, 0.2f).status().code(), "no_door");
  EXPECT_EQ(PickDoor({}, Eigen::Vector2f::Zero()).status().code(), "no_door");
}

}  // namespace
}  // namespace autochair::nav::doors
