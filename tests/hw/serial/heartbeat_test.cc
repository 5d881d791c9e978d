// The drive's heartbeat contract (hw/README.md, "Heartbeat contract"): the host's COMMAND is the
// heartbeat, sent every tick; the board zeroes its output 300 ms after the last one. These tests
// check the host's half on the wire and the board's half on the fake board, which applies the
// firmware's watchdog.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "hw/serial/serial_drive.h"
#include "nav/core/clock.h"
#include "tests/hw/serial/fake_board.h"

namespace autochair::hw::serial {
namespace {

using fake::Eventually;
using fake::FakeBoard;
using std::chrono::milliseconds;
using SteadyClock = std::chrono::steady_clock;

struct Rig {
  std::unique_ptr<FakeBoard> board;
  std::unique_ptr<SerialDrive> drive;
};

Rig StartRig() {
  Rig rig;
  rig.board = FakeBoard::Create();
  if (!rig.board) return rig;
  rig.board->Start();
  SerialDriveOptions options;
  options.device = rig.board->device_path();
  auto drive = SerialDrive::Open(options);
  EXPECT_TRUE(drive.ok()) << drive.status().ToString();
  if (drive.ok()) rig.drive = std::move(drive).value();
  return rig;
}

// Sends `command` every period_ms of wall time for `duration`, polling between.
void DriveFor(SerialDrive& drive, const JoystickCommand& command, milliseconds duration,
              milliseconds period = milliseconds(100)) {
  nav::WallClock clock;
  const auto end = SteadyClock::now() + duration;
  auto next = SteadyClock::now();
  while (next < end) {
    drive.Send(command, clock.Now());
    drive.PollTicks(clock.Now());
    next += period;
    std::this_thread::sleep_until(next);
  }
}

TEST(HeartbeatTest, ThePeriodLeavesRoomForALostCommandWithinTheBoardTimeout) {
  const SerialDriveOptions defaults;
  EXPECT_EQ(defaults.command_period_ms, 100);
  EXPECT_EQ(kBoardWatchdogMs, 300);
  EXPECT_LE(2 * defaults.command_period_ms, kBoardWatchdogMs);
  EXPECT_TRUE(defaults.Validate().ok());
}

// An unchanged command is still written every period: it is the heartbeat, never coalesced away
// at the tick's rate.
TEST(HeartbeatTest, EveryTickWritesACommandEvenWhenItIsUnchanged) {
  Rig rig = StartRig();
  ASSERT_TRUE(rig.board && rig.drive);
  const nav::Time t0 = nav::WallClock().Now();
  constexpr int kTicks = 20;
  for (int k = 0; k < kTicks; ++k) rig.drive->Send({0, 0}, t0 + milliseconds(100 * k));
  EXPECT_EQ(rig.drive->stats().commands_sent, static_cast<std::uint64_t>(kTicks));
  EXPECT_EQ(rig.drive->stats().commands_coalesced, 0u);
  ASSERT_TRUE(Eventually([&] { return rig.board->commands().size() == kTicks; }))
      << rig.board->commands().size();
  const auto commands = rig.board->commands();
  for (int k = 1; k < kTicks; ++k) {
    EXPECT_EQ(static_cast<std::uint8_t>(commands[k].seq - commands[k - 1].seq), 1) << k;
  }
}

// A host ticking at 10 Hz in real time: the board hears it at least every 300 ms, so its
// watchdog never expires while the host lives.
TEST(HeartbeatTest, ATenHertzHostKeepsTheWatchdogFed) {
  Rig rig = StartRig();
  ASSERT_TRUE(rig.board && rig.drive);
  DriveFor(*rig.drive, {40, 0}, milliseconds(1500));
  const auto commands = rig.board->commands();
  ASSERT_GE(commands.size(), 10u);
  milliseconds worst{0};
  for (std::size_t k = 1; k < commands.size(); ++k) {
    worst = std::max(worst,
                     std::chrono::duration_cast<milliseconds>(commands[k].at - commands[k - 1].at));
  }
  EXPECT_LT(worst.count(), kBoardWatchdogMs) << "longest gap between commands";
  EXPECT_FALSE(rig.board->watchdog_expired_at());
  EXPECT_EQ(rig.board->output().forward, 40);
}

// The host stops sending (killed, hung, stalled tick; tests/hw/serial/serial_drive_test.cc kills
// a real process): the board's output is neutral within its timeout of the last command.
TEST(HeartbeatTest, WhenTheHostFallsSilentTheBoardIsNeutralWithinItsTimeout) {
  Rig rig = StartRig();
  ASSERT_TRUE(rig.board && rig.drive);
  DriveFor(*rig.drive, {60, -20}, milliseconds(500));
  ASSERT_EQ(rig.board->output().forward, 60);
  ASSERT_TRUE(Eventually([&] { return rig.board->watchdog_expired_at().has_value(); }));
  const auto last = rig.board->commands().back();
  const auto neutral_after =
      std::chrono::duration_cast<milliseconds>(*rig.board->watchdog_expired_at() - last.at);
  EXPECT_GE(neutral_after.count(), kBoardWatchdogMs);
  // The board's loop wakes every 2 ms; a loaded machine may add a little.
  EXPECT_LE(neutral_after.count(), kBoardWatchdogMs + 50);
  EXPECT_EQ(rig.board->output().forward, 0);
  EXPECT_EQ(rig.board->output().turn, 0);
  EXPECT_EQ(last.command, (Command{60, -20}));  // nothing told it to stop
}

}  // namespace
}  // namespace autochair::hw::serial
