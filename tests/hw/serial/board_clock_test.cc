#include "hw/serial/board_clock.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace autochair::hw::serial {
namespace {

using std::chrono::milliseconds;

// The board's clock starts at 0 when host time is 1000 s.
constexpr double kBootS = 1000.0;

double ErrorMs(nav::Time stamp, double true_s) { return (nav::ToSeconds(stamp) - true_s) * 1e3; }

TEST(BoardClockTest, ConvergesToTheLeastDelayedReport) {
  BoardClock clock;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> delay_s(0.002, 0.1);  // read up to a tick late
  double worst_late_ms = 0;
  for (int i = 0; i < 200; ++i) {
    const std::int64_t board_ms = 50 * i;
    const double true_s = kBootS + board_ms * 1e-3;
    const nav::Time received = nav::TimeFromSeconds(true_s + delay_s(rng));
    const nav::Time stamp = clock.ToHost(board_ms, received);
    EXPECT_LE(stamp, received);
    if (i >= 50) worst_late_ms = std::max(worst_late_ms, ErrorMs(stamp, true_s));
  }
  // Stamping at the read would be up to 100 ms late; the estimate is within a few ms.
  EXPECT_LT(worst_late_ms, 10.0);
  EXPECT_GE(worst_late_ms, 0.0);
}

TEST(BoardClockTest, FollowsABoardClockRunningSlow) {
  // 1000 ppm slow, twenty times worse than a poor crystal: the creep keeps up.
  BoardClock clock;
  double worst_ms = 0;
  for (int i = 0; i < 20000; ++i) {
    const double true_s = kBootS + i * 0.05;
    const auto board_ms = static_cast<std::int64_t>(std::llround(i * 50 * (1 - 1e-3)));
    const nav::Time stamp = clock.ToHost(board_ms, nav::TimeFromSeconds(true_s + 0.005));
    worst_ms = std::max(worst_ms, std::abs(ErrorMs(stamp, true_s)));
  }
  EXPECT_LT(worst_ms, 10.0);
}

TEST(BoardClockTest, FollowsABoardClockRunningFast) {
  BoardClock clock;
  double worst_ms = 0;
  for (int i = 0; i < 20000; ++i) {
    const double true_s = kBootS + i * 0.05;
    const auto board_ms = static_cast<std::int64_t>(std::llround(i * 50 * (1 + 1e-3)));
    const nav::Time stamp = clock.ToHost(board_ms, nav::TimeFromSeconds(true_s + 0.005));
    worst_ms = std::max(worst_ms, std::abs(ErrorMs(stamp, true_s)));
  }
  EXPECT_LT(worst_ms, 10.0);
}

TEST(BoardClockTest, ReestimatesAfterAJumpOrAReset) {
  BoardClock clock;
  clock.ToHost(0, nav::TimeFromSeconds(kBootS));
  // The board clock stood still for 5 s (it was halted in a debugger, say): far beyond any
  // plausible read delay, so the new offset is taken at once, not crept towards.
  const nav::Time later = nav::TimeFromSeconds(kBootS + 5.0);
  EXPECT_NEAR(nav::ToSeconds(clock.ToHost(50, later)), kBootS + 5.0, 1e-3);
  clock.Reset();
  const nav::Time received = nav::TimeFromSeconds(kBootS + 6.0);
  EXPECT_EQ(clock.ToHost(7, received), received);
  EXPECT_NEAR(nav::ToSeconds(clock.ToHost(57, received + milliseconds(60))), kBootS + 6.05, 1e-3);
}

}  // namespace
}  // namespace autochair::hw::serial
