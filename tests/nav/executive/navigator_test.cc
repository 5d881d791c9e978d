#include "nav/executive/navigator.h"

#include <gtest/gtest.h>

#include <functional>

namespace autochair::nav::executive {
namespace {

// A planner whose answer the test sets; counts its calls.
class ScriptedPlanner final : public PlannerPort {
 public:
  PlanOutcome Plan(const Pose2& start, const Pose2& goal) override {
    ++calls;
    if (answer) return answer(start, goal);
    return {Status::Ok(), {start, goal}, false};
  }
  std::function<PlanOutcome(const Pose2&, const Pose2&)> answer;
  int calls = 0;
};

// A follower that drives at 0.5 m/s, or reports what the test says.
class ScriptedFollower final : public FollowerPort {
 public:
  void SetPath(const std::vector<Pose2>& path) override { path_size = path.size(); }
  FollowOutcome Follow(const Pose2&, const Twist&, Time) override {
    if (flap)
      status = status == FollowStatus::kBlocked ? FollowStatus::kFollowing : FollowStatus::kBlocked;
    if (status == FollowStatus::kYielding) return {Twist{-0.2, 0.3}, status};
    return {status == FollowStatus::kFollowing ? Twist{speed, 0.0} : Twist{}, status};
  }
  bool flap = false;   // alternate between following and blocked on every call
  double speed = 0.5;  // m/s while following
  void Reset() override { ++resets; }
  FollowStatus status = FollowStatus::kFollowing;
  std::size_t path_size = 0;
  int resets = 0;
};

class NavigatorTest : public ::testing::Test {
 protected:
  NavigatorTest() : nav_(NavigatorOptions{}, planner_, follower_) {}

  // One 10 Hz tick at the current pose; the pose integrates the command.
  Twist Tick(bool localized = true) {
    NavigatorInput in;
    in.now = now_;
    if (localized) in.map_T_base = pose_;
    in.estop_latched = estop_;
    in.map_version = map_version_;
    const Twist cmd = nav_.Step(in);
    pose_ = pose_ * Pose2(cmd.linear * 0.1, 0.0, cmd.angular * 0.1);
    now_ += FromSeconds(0.1);
    return cmd;
  }
  std::vector<std::string> EventCodes() {
    std::vector<std::string> codes;
    for (const auto& e : nav_.TakeEvents()) codes.push_back(e.code);
    return codes;
  }

  ScriptedPlanner planner_;
  ScriptedFollower follower_;
  Navigator nav_;
  Time now_ = TimeFromSeconds(100.0);
  Pose2 pose_;
  bool estop_ = false;
  std::uint64_t map_version_ = 1;
};

TEST_F(NavigatorTest, DrivesToTheGoalAndArrives) {
  ASSERT_TRUE(nav_.Start({{Pose2(3, 0, 0), "kitchen"}}, now_).ok());
  EXPECT_EQ(Tick().linear, 0.5);
  EXPECT_EQ(nav_.state(), MissionState::kDriving);
  EXPECT_EQ(follower_.path_size, 2u);
  follower_.status = FollowStatus::kArrived;
  EXPECT_TRUE(Tick().IsZero());
  EXPECT_EQ(nav_.state(), MissionState::kArrived);
  EXPECT_EQ(EventCodes(), (std::vector<std::string>{"goal_accepted", "driving", "arrived"}));
  EXPECT_TRUE(Tick().IsZero());  // stays put once there
}

TEST_F(NavigatorTest, EmptyMissionIsRefused) {
  EXPECT_EQ(nav_.Start({}, now_).code(), "invalid_goal");
  EXPECT_EQ(nav_.state(), MissionState::kIdle);
}

TEST_F(NavigatorTest, GoalInAWallFailsAtOnce) {
  planner_.answer = [](const Pose2&, const Pose2&) {
    return PlanOutcome{Status::Error("goal_occupied", "The goal is inside an obstacle"), {}, false};
  };
  ASSERT_TRUE(nav_.Start({{Pose2(3, 0, 0), ""}}, now_).ok());
  EXPECT_TRUE(Tick().IsZero());
  EXPECT_EQ(nav_.state(), MissionState::kFailed);
  EXPECT_EQ(nav_.failure().code(), "goal_occupied");
}

TEST_F(NavigatorTest, APersonOnTheGoalIsWaitedFor) {
  planner_.answer = [](const Pose2&, const Pose2&) {
    return PlanOutcome{Status::Error("goal_occupied", "someone is there"), {}, true};
  };
  ASSERT_TRUE(nav_.Start({{Pose2(3, 0, 0), ""}}, now_).ok());
  Tick();
  EXPECT_EQ(nav_.state(), MissionState::kWaiting);
  planner_.answer = nullptr;  // they walk away
  for (int i = 0; i < 10 && nav_.state() != MissionState::kDriving; ++i) Tick();
  EXPECT_EQ(nav_.state(), MissionState::kDriving);
}

TEST_F(NavigatorTest, BlockedForGoodRecoversABoundedNumberOfTimesThenFails) {
  ASSERT_TRUE(nav_.Start({{Pose2(10, 0, 0), ""}}, now_).ok());
  follower_.status = FollowStatus::kBlocked;
  bool backed_up = false;
  int ticks = 0;
  for (; ticks < 1000 && IsActive(nav_.state()); ++ticks) {
    const Twist cmd = Tick();
    EXPECT_LE(cmd.linear, 0.0) << "never drives on into the blockage";
    backed_up |= cmd.linear < 0.0;
  }
  EXPECT_EQ(nav_.state(), MissionState::kFailed);
  EXPECT_EQ(nav_.failure().code(), "blocked");
  EXPECT_TRUE(backed_up);
  EXPECT_EQ(nav_.recoveries_used(), NavigatorOptions{}.max_recoveries);
  // (wait + back-up) per recovery plus the last wait, at 10 Hz, with slack.
  const NavigatorOptions o;
  EXPECT_LT(ticks, 10 * ((o.max_recoveries + 1) * (o.wait_for_clear_s + o.backup_timeout_s) + 5));
  const auto codes = EventCodes();
  EXPECT_EQ(codes.back(), "blocked");
  EXPECT_EQ(std::count(codes.begin(), codes.end(), "backing_up"), o.max_recoveries);
}

TEST_F(NavigatorTest, FlappingBetweenBlockedAndClearWithoutProgressStillEnds) {
  ASSERT_TRUE(nav_.Start({{Pose2(10, 0, 0), ""}}, now_).ok());
  follower_.flap = true;
  follower_.speed = 0.0;  // "following" but going nowhere
  int ticks = 0;
  for (; ticks < 3000 && IsActive(nav_.state()); ++ticks) Tick();
  EXPECT_EQ(nav_.state(), MissionState::kFailed);
  EXPECT_EQ(nav_.failure().code(), "blocked");
  const NavigatorOptions o;
  EXPECT_LT(ticks, 10 * (o.max_recoveries + 1) * (o.stall_timeout_s + o.backup_timeout_s + 2));
}

TEST_F(NavigatorTest, ABlockageThatClearsIsDrivenOn) {
  ASSERT_TRUE(nav_.Start({{Pose2(10, 0, 0), ""}}, now_).ok());
  Tick();
  follower_.status = FollowStatus::kBlocked;
  Tick();
  EXPECT_EQ(nav_.state(), MissionState::kWaiting);
  for (int i = 0; i < 20; ++i) EXPECT_TRUE(Tick().IsZero());
  follower_.status = FollowStatus::kFollowing;
  EXPECT_EQ(Tick().linear, 0.5);
  EXPECT_EQ(nav_.state(), MissionState::kDriving);
}

TEST_F(NavigatorTest, MakingWayWaitsAndPassesTheFollowersMoveOn) {
  ASSERT_TRUE(nav_.Start({{Pose2(10, 0, 0), ""}}, now_).ok());
  Tick();
  EventCodes();
  follower_.status = FollowStatus::kYielding;
  const Twist away = Tick();
  EXPECT_EQ(nav_.state(), MissionState::kWaiting);
  EXPECT_EQ(away.linear, -0.2);  // the way out, not a stop
  EXPECT_EQ(away.angular, 0.3);
  EXPECT_EQ(EventCodes(), std::vector<std::string>{"yielding"});
  for (int i = 0; i < 5; ++i) EXPECT_EQ(Tick().linear, -0.2);  // still waiting, still moving
  EXPECT_EQ(nav_.state(), MissionState::kWaiting);
  follower_.status = FollowStatus::kFollowing;
  EXPECT_EQ(Tick().linear, 0.5);
  EXPECT_EQ(nav_.state(), MissionState::kDriving);
}

TEST_F(NavigatorTest, ReplansOncePerSecondAndWhenTheMapChanges) {
  ASSERT_TRUE(nav_.Start({{Pose2(30, 0, 0), ""}}, now_).ok());
  for (int i = 0; i < 30; ++i) Tick();  // 3 s
  EXPECT_GE(planner_.calls, 3);
  EXPECT_LE(planner_.calls, 4);
  const int before = planner_.calls;
  ++map_version_;
  Tick();
  EXPECT_EQ(planner_.calls, before + 1);
}

TEST_F(NavigatorTest, ALocalizationJumpReplansAtOnce) {
  ASSERT_TRUE(nav_.Start({{Pose2(30, 0, 0), ""}}, now_).ok());
  Tick();
  Tick();
  const int before = planner_.calls;
  pose_ = Pose2(pose_.x() + 1.0, pose_.y(), pose_.yaw());
  Tick();
  EXPECT_EQ(planner_.calls, before + 1);
}

TEST_F(NavigatorTest, EstopEndsTheMission) {
  ASSERT_TRUE(nav_.Start({{Pose2(30, 0, 0), ""}}, now_).ok());
  Tick();
  estop_ = true;
  EXPECT_TRUE(Tick().IsZero());
  EXPECT_EQ(nav_.state(), MissionState::kStopped);
  estop_ = false;
  EXPECT_TRUE(Tick().IsZero());  // resuming the e-stop does not restart the mission
  EXPECT_EQ(nav_.state(), MissionState::kStopped);
}

TEST_F(NavigatorTest, LostLocalizationStopsThenFails) {
  ASSERT_TRUE(nav_.Start({{Pose2(30, 0, 0), ""}}, now_).ok());
  Tick();
  for (int i = 0; i < 10; ++i) EXPECT_TRUE(Tick(/*localized=*/false).IsZero());
  EXPECT_TRUE(IsActive(nav_.state()));
  for (int i = 0; i < 15; ++i) Tick(false);
  EXPECT_EQ(nav_.state(), MissionState::kFailed);
  EXPECT_EQ(nav_.failure().code(), "localization_lost");
}

TEST_F(NavigatorTest, WaypointsAreVisitedInOrder) {
  std::vector<Pose2> goals_planned;
  planner_.answer = [&](const Pose2& s, const Pose2& g) {
    if (goals_planned.empty() || !(goals_planned.back() == g)) goals_planned.push_back(g);
    return PlanOutcome{Status::Ok(), {s, g}, false};
  };
  ASSERT_TRUE(nav_.Start({{Pose2(1, 0, 0), "hall"}, {Pose2(2, 0, 0), "kitchen"}}, now_).ok());
  Tick();
  follower_.status = FollowStatus::kArrived;
  Tick();
  EXPECT_EQ(nav_.state(), MissionState::kPlanning);
  EXPECT_EQ(nav_.waypoints_left(), 1u);
  follower_.status = FollowStatus::kFollowing;
  Tick();
  follower_.status = FollowStatus::kArrived;
  Tick();
  EXPECT_EQ(nav_.state(), MissionState::kArrived);
  ASSERT_EQ(goals_planned.size(), 2u);
  EXPECT_EQ(goals_planned[1], Pose2(2, 0, 0));
}

TEST_F(NavigatorTest, CancelStopsAndIsReported) {
  ASSERT_TRUE(nav_.Start({{Pose2(30, 0, 0), ""}}, now_).ok());
  Tick();
  nav_.Cancel(now_, "Cancelled on the tablet");
  EXPECT_EQ(nav_.state(), MissionState::kCancelled);
  EXPECT_TRUE(Tick().IsZero());
  EXPECT_EQ(EventCodes().back(), "cancelled");
}

}  // namespace
}  // namespace autochair::nav::executive
