#include "hw/sim/simulator.h"

#include <gtest/gtest.h>

#include "hw/sim/bundled_worlds.h"
#include "hw/sim/sim_devices.h"

namespace autochair::hw::sim {
namespace {

// A 6 m x 4 m room with the chair in the middle facing +x.
World Room() {
  World w;
  w.name = "room";
  auto wall = [&](Eigen::Vector2d a, Eigen::Vector2d b) {
    Wall x;
    x.from = a;
    x.to = b;
    w.walls.push_back(x);
  };
  wall({0, 0}, {6, 0});
  wall({6, 0}, {6, 4});
  wall({6, 4}, {0, 4});
  wall({0, 4}, {0, 0});
  return w;
}

SimulatorOptions Options(int seed) {
  SimulatorOptions o;
  o.seed = seed;
  return o;
}

struct Trace {
  std::vector<nav::Pose2> poses;
  std::vector<std::vector<std::uint16_t>> depths;
  std::vector<WheelTicks> ticks;
};

Trace Drive(int seed) {
  Simulator sim(Room(), Options(seed), nav::ChairModel{}, nav::Pose2(2, 2, 0), nav::Time{});
  Trace t;
  for (int k = 1; k <= 50; ++k) {
    const nav::Time now = nav::TimeFromSeconds(0.1 * k);
    sim.SetJoystick({k < 25 ? 30 : -20, k % 10 < 5 ? 20 : -20}, now);
    sim.AdvanceTo(now);
    t.poses.push_back(sim.true_pose());
    t.ticks.push_back(sim.ticks());
    if (auto f = sim.TakeFrame()) t.depths.push_back(f->frame.depth_mm);
  }
  return t;
}

TEST(SimulatorTest, SameSeedSameWorldSameCommandsGiveIdenticalRuns) {
  const Trace a = Drive(3), b = Drive(3), c = Drive(4);
  ASSERT_EQ(a.poses.size(), b.poses.size());
  EXPECT_EQ(a.poses, b.poses);
  EXPECT_EQ(a.depths, b.depths);
  for (std::size_t i = 0; i < a.ticks.size(); ++i) {
    EXPECT_EQ(a.ticks[i].left, b.ticks[i].left);
    EXPECT_EQ(a.ticks[i].right, b.ticks[i].right);
  }
  EXPECT_NE(a.depths, c.depths);  // another seed: other noise
}

TEST(SimulatorTest, CameraFramesArriveAtTheirRateWithCaptureStamps) {
  Simulator sim(Room(), Options(1), nav::ChairModel{}, nav::Pose2(2, 2, 0), nav::Time{});
  std::vector<double> stamps;
  for (int k = 1; k <= 10; ++k) {
    sim.AdvanceTo(nav::TimeFromSeconds(0.1 * k));
    if (auto f = sim.TakeFrame()) stamps.push_back(nav::ToSeconds(f->frame.stamp));
  }
  ASSERT_EQ(stamps.size(), 10u);
  for (std::size_t i = 0; i < stamps.size(); ++i) EXPECT_NEAR(stamps[i], 0.1 * (i + 1), 1e-8);
  EXPECT_FALSE(sim.TakeFrame().has_value());  // each frame is delivered once
}

TEST(SimulatorTest, AContactIsRecordedAndStopsTheChair) {
  Simulator sim(Room(), Options(1), nav::ChairModel{}, nav::Pose2(4, 2, 0), nav::Time{});
  for (int k = 1; k <= 60; ++k) {
    const nav::Time now = nav::TimeFromSeconds(0.1 * k);
    sim.SetJoystick({60, 0}, now);
    sim.AdvanceTo(now);
  }
  ASSERT_EQ(sim.contacts().size(), 1u);
  EXPECT_EQ(sim.contacts()[0].what, "wall 1");
  EXPECT_EQ(sim.contacts()[0].hit_class, HitClass::kWall);
  // Front edge at x + 0.535 stopped short of the wall face at 5.94.
  EXPECT_LT(sim.true_pose().x() + 0.535, 5.94);
  EXPECT_GT(sim.true_pose().x() + 0.535, 5.80);
  EXPECT_EQ(sim.true_speed(), 0.0);
  SimDrive drive(sim);
  ASSERT_EQ(drive.status(sim.now()).faults.size(), 1u);
  EXPECT_EQ(drive.status(sim.now()).faults[0], DriveFault::kContact);
}

TEST(SimulatorTest, PeopleWalkTheirPathAndDoNotAvoidTheChair) {
  World w = Room();
  Person p;
  p.name = "visitor";
  p.path = {{2, 0.5}, {2, 3.5}};
  p.speed = 1.0;
  w.people.push_back(p);
  Simulator sim(std::move(w), Options(1), nav::ChairModel{}, nav::Pose2(2, 2, 0), nav::Time{});
  sim.AdvanceTo(nav::TimeFromSeconds(2.0));
  ASSERT_EQ(sim.contacts().size(), 1u);
  EXPECT_EQ(sim.contacts()[0].what, "person visitor");
  EXPECT_EQ(sim.contacts()[0].hit_class, HitClass::kPerson);
}

TEST(SimulatorTest, EveryBundledWorldStartsWithAFreeFootprint) {
  for (const std::string& name : BundledWorldNames()) {
    SimulatorOptions o;
    o.world = name;
    auto sim = MakeSimulator(o, nav::ChairModel{}, nav::Time{});
    ASSERT_TRUE(sim.ok()) << name << ": " << sim.status().ToString();
    (*sim)->AdvanceTo(nav::TimeFromSeconds(0.5));
    EXPECT_TRUE((*sim)->contacts().empty()) << name << ": " << (*sim)->contacts()[0].what;
    EXPECT_TRUE((*sim)->TakeFrame().has_value());
  }
}

TEST(SimulatorTest, AnUnknownStartIsAnError) {
  SimulatorOptions o;
  o.start = "nowhere";
  auto sim = MakeSimulator(o, nav::ChairModel{}, nav::Time{});
  ASSERT_FALSE(sim.ok());
  EXPECT_NE(sim.status().message().find("no start named 'nowhere'"), std::string::npos);
}

}  // namespace
}  // namespace autochair::hw::sim
