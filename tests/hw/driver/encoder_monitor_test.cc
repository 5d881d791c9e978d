#include "hw/driver/encoder_monitor.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace autochair::hw {
namespace {

nav::Time At(double t) { return nav::TimeFromSeconds(t); }
WheelTicks Ticks(double t, std::int64_t l, std::int64_t r) { return {At(t), l, r}; }
bool Has(const DriveStatus& s, DriveFault f) {
  return std::find(s.faults.begin(), s.faults.end(), f) != s.faults.end();
}
DriveStatus Faults(const EncoderMonitor& m) {
  DriveStatus s;
  m.AddFaults(s);
  return s;
}

TEST(EncoderMonitorTest, WheelsThatCountWhileDrivenAreHealthy) {
  EncoderMonitor m{nav::ChairModel{}};
  for (int i = 0; i <= 50; ++i)
    m.Update(At(0.1 * i), {50, 0}, Ticks(0.1 * i, 40 * i, 40 * i), false);
  EXPECT_TRUE(Faults(m).faults.empty());
}

TEST(EncoderMonitorTest, StandingStillWithoutACommandIsNotFrozen) {
  EncoderMonitor m{nav::ChairModel{}};
  // Deflections below the dead band (5 % forward is 0.08 m/s) do not count as driving.
  for (int i = 0; i <= 50; ++i) m.Update(At(0.1 * i), {5, 0}, Ticks(0.1 * i, 7, 7), false);
  EXPECT_TRUE(Faults(m).faults.empty());
}

TEST(EncoderMonitorTest, AWheelThatStopsCountingWhileDrivenIsFrozenAfterTheDelay) {
  EncoderMonitor m{nav::ChairModel{}};
  int i = 0;
  for (; i <= 10; ++i) m.Update(At(0.1 * i), {50, 0}, Ticks(0.1 * i, 40 * i, 40 * i), false);
  // From 1.0 s the left count stands still, with fresh stamps.
  for (; i <= 20; ++i) {
    m.Update(At(0.1 * i), {50, 0}, Ticks(0.1 * i, 400, 40 * i), false);
    EXPECT_FALSE(m.frozen()) << "at " << 0.1 * i << " s";
  }
  m.Update(At(2.1), {50, 0}, Ticks(2.1, 400, 840), false);
  const DriveStatus s = Faults(m);
  EXPECT_TRUE(Has(s, DriveFault::kEncoderFrozen));
  EXPECT_NE(s.detail.find("left wheel encoder"), std::string::npos) << s.detail;
  // The output is zero now, so the wheel will not move: the fault stays until it counts again.
  for (int k = 22; k < 60; ++k) m.Update(At(0.1 * k), {0, 0}, Ticks(0.1 * k, 400, 840), false);
  EXPECT_TRUE(m.frozen());
  m.Update(At(6.0), {0, 0}, Ticks(6.0, 401, 840), false);
  EXPECT_FALSE(m.frozen());
}

TEST(EncoderMonitorTest, TheInnerWheelOfATightCurveMayStandStill) {
  nav::ChairModel chair;
  EncoderMonitor m{chair};
  // forward 20 % and the turn that makes the left rim speed ~0 (v = w * half): 76 %.
  const double v = 0.2 * chair.max_speed;
  const int turn = static_cast<int>(v / (chair.wheel_separation / 2) / chair.max_turn_rate * 100);
  for (int i = 0; i <= 30; ++i) m.Update(At(0.1 * i), {20, turn}, Ticks(0.1 * i, 3, 90 * i), false);
  EXPECT_FALSE(m.frozen());
}

TEST(EncoderMonitorTest, NoCountsAtAllWhileDrivenIsFrozenToo) {
  EncoderMonitor m{nav::ChairModel{}};
  m.Update(At(0.0), {60, 0}, Ticks(0.0, 0, 0), false);
  for (int i = 1; i <= 12; ++i) m.Update(At(0.1 * i), {60, 0}, std::nullopt, false);
  EXPECT_TRUE(Has(Faults(m), DriveFault::kEncoderFrozen));
}

TEST(EncoderMonitorTest, AJumpIsAFaultForTheHoldTime) {
  EncoderMonitor m{nav::ChairModel{}};
  m.Update(At(0.0), {0, 0}, Ticks(0.0, 0, 0), false);
  m.Update(At(0.1), {0, 0}, Ticks(0.1, 900000, 0), true);
  EXPECT_TRUE(Has(Faults(m), DriveFault::kEncoderJump));
  m.Update(At(2.0), {0, 0}, Ticks(2.0, 900000, 0), false);
  EXPECT_TRUE(m.jumping());
  m.Update(At(2.2), {0, 0}, Ticks(2.2, 900000, 0), false);
  EXPECT_FALSE(m.jumping());
  EXPECT_TRUE(Faults(m).faults.empty());
}

}  // namespace
}  // namespace autochair::hw
