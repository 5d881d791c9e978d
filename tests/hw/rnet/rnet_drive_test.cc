#include "hw/rnet/rnet_drive.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "hw/rnet/rnet_frames.h"
#include "nav/core/clock.h"
#include "server/config/options_json.h"
#include "tests/hw/rnet/fake_can_bus.h"

namespace autochair::hw::rnet {
namespace {

using fake::FakeCanNetwork;
using fake::SentFrame;
using std::chrono::milliseconds;
using ::testing::HasSubstr;

constexpr milliseconds kTick(100);  // the runtime's 10 Hz

bool HasFault(const DriveStatus& status, DriveFault fault) {
  return std::find(status.faults.begin(), status.faults.end(), fault) != status.faults.end();
}

// The other nodes are checked by one test; the rest isolate the transmit side.
RnetDriveOptions QuietBusOptions() {
  RnetDriveOptions options;
  options.bus_silent_timeout_ms = 0;
  return options;
}

// A drive on a fake bus, on a manual clock, pumped the way RnetDriveThread pumps it.
struct Rig {
  explicit Rig(RnetDriveOptions options = QuietBusOptions()) {
    auto created = RnetDrive::Create(options, net.Opener(), clock.Now());
    EXPECT_TRUE(created.ok()) << created.status().message();
    if (created.ok()) drive = std::move(created).value();
  }
  nav::Time now() const { return clock.Now(); }
  // Pumps every `step` for `total`; with a command, Send runs every 100 ms like the tick.
  void Run(nav::Duration total, nav::Duration step = milliseconds(1),
           std::optional<JoystickCommand> command = std::nullopt) {
    const nav::Time end = now() + total;
    while (now() < end) {
      if (command && (!next_tick || now() >= *next_tick)) {
        drive->Send(*command, now());
        last_send = now();
        next_tick = now() + kTick;
      }
      drive->Service(now());
      clock.Advance(step);
    }
  }
  DriveStatus status() const { return drive->status(now()); }

  nav::ManualClock clock{nav::TimeFromSeconds(1000)};
  FakeCanNetwork net{clock};
  std::unique_ptr<RnetDrive> drive;
  std::optional<nav::Time> next_tick;
  nav::Time last_send{};
};

std::vector<SentFrame> Between(const std::vector<SentFrame>& frames, nav::Time from, nav::Time to) {
  std::vector<SentFrame> out;
  for (const SentFrame& f : frames) {
    if (f.at >= from && f.at <= to) out.push_back(f);
  }
  return out;
}

JoystickCommand Decoded(const SentFrame& f) {
  std::optional<JoystickCommand> c = DecodeJoystick(f.frame);
  EXPECT_TRUE(c.has_value()) << ToCandump(f.frame);
  return c.value_or(JoystickCommand{-999, -999});
}

std::int64_t Ms(nav::Duration d) { return std::chrono::duration_cast<milliseconds>(d).count(); }

// --- options -----------------------------------------------------------------------------------

struct KeyCollector {
  std::vector<std::string> keys;
  template <class T>
  void Field(const char* key, T&, const char*, nav::Range = {}) {
    keys.push_back(key);
  }
};

TEST(RnetDriveOptionsTest, NamesEveryFieldAndDefaultsAreValid) {
  RnetDriveOptions options;
  KeyCollector keys;
  options.VisitFields(keys);
  EXPECT_THAT(keys.keys, ::testing::ElementsAre("interface", "joystick_device", "speed_cap_percent",
                                                "command_timeout_ms", "neutral_hold_ms",
                                                "tx_stall_timeout_ms", "bus_error_hold_ms",
                                                "bus_silent_timeout_ms", "reopen_interval_ms"));
  EXPECT_EQ(options.interface, "can0");
  EXPECT_EQ(options.joystick_device, 1);
  EXPECT_EQ(options.command_timeout_ms, 300);
  EXPECT_TRUE(options.Validate().ok());
}

TEST(RnetDriveOptionsTest, ValidateRejectsBadValuesNamingTheKey) {
  auto message = [](auto change) {
    RnetDriveOptions o;
    change(o);
    return o.Validate().message();
  };
  EXPECT_THAT(message([](auto& o) { o.interface = ""; }), HasSubstr("interface"));
  EXPECT_THAT(message([](auto& o) { o.interface = "can0; reboot"; }), HasSubstr("interface"));
  EXPECT_THAT(message([](auto& o) { o.interface = "a-very-long-ifname"; }), HasSubstr("interface"));
  EXPECT_THAT(message([](auto& o) { o.joystick_device = 16; }), HasSubstr("joystick_device"));
  EXPECT_THAT(message([](auto& o) { o.speed_cap_percent = 101; }), HasSubstr("speed_cap_percent"));
  EXPECT_THAT(message([](auto& o) { o.command_timeout_ms = 100; }),
              HasSubstr("command_timeout_ms"));
  EXPECT_THAT(message([](auto& o) { o.tx_stall_timeout_ms = 10; }),
              HasSubstr("tx_stall_timeout_ms"));
  EXPECT_THAT(message([](auto& o) { o.bus_silent_timeout_ms = 50; }),
              HasSubstr("bus_silent_timeout_ms"));
  RnetDriveOptions bad;
  bad.speed_cap_percent = -1;
  nav::ManualClock clock;
  FakeCanNetwork net(clock);
  auto drive = RnetDrive::Create(bad, net.Opener(), clock.Now());
  ASSERT_FALSE(drive.ok());
  EXPECT_EQ(drive.status().code(), "invalid_config");
  EXPECT_EQ(net.open_attempts(), 0);
}

// The config's reader (server/config/options_json.h) parses the section through VisitFields.
nav::Status ParseRnet(const std::string& text, RnetDriveOptions& options) {
  return server::JsonOptionsReader(nlohmann::json::parse(text), "test.json", "devices.rnet")
      .Read(options);
}

TEST(RnetDriveOptionsTest, ParsesKnownKeysAndRejectsUnknownOnes) {
  RnetDriveOptions options;
  ASSERT_TRUE(ParseRnet(R"({"interface": "vcan0", "speed_cap_percent": 30,
                            "joystick_device": 0, "bus_silent_timeout_ms": 0})",
                        options)
                  .ok());
  EXPECT_EQ(options.interface, "vcan0");
  EXPECT_EQ(options.speed_cap_percent, 30);
  EXPECT_EQ(options.joystick_device, 0);
  EXPECT_EQ(options.bus_silent_timeout_ms, 0);
  EXPECT_EQ(options.command_timeout_ms, 300);  // absent: default

  RnetDriveOptions unknown;
  nav::Status s = ParseRnet(R"({"speed_cap": 30})", unknown);
  EXPECT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("speed_cap"));
  EXPECT_THAT(s.message(), HasSubstr("unknown key"));

  RnetDriveOptions range;
  s = ParseRnet(R"({"speed_cap_percent": 150})", range);
  EXPECT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("speed_cap_percent"));

  RnetDriveOptions invalid;
  s = ParseRnet(R"({"interface": "can 0"})", invalid);
  EXPECT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("interface"));
}

// --- timing --------------------------------------------------------------------------------------

TEST(RnetDriveTest, SendsNothingBeforeTheFirstCommand) {
  Rig rig;
  rig.Run(milliseconds(1000));
  EXPECT_TRUE(rig.net.sent().empty());
  EXPECT_EQ(rig.drive->tx_state(), RnetTxState::kSilent);
  EXPECT_FALSE(rig.drive->PollTicks(rig.now()).has_value());
}

TEST(RnetDriveTest, JoystickEvery10MsAndHeartbeatEvery100Ms) {
  Rig rig;
  const nav::Time start = rig.now();
  rig.Run(milliseconds(2000), milliseconds(1), JoystickCommand{.forward = 30, .turn = 10});
  const std::vector<SentFrame> sent = rig.net.sent();
  const std::vector<SentFrame> joy = fake::JoystickFrames(sent);
  const std::vector<SentFrame> beats = fake::Heartbeats(sent);
  ASSERT_EQ(joy.size(), 200u);
  ASSERT_EQ(beats.size(), 20u);
  EXPECT_EQ(joy.size() + beats.size(), sent.size());  // nothing else on the wire
  EXPECT_EQ(joy.front().at, start);                   // the first command goes out at once
  EXPECT_EQ(beats.front().at, start);
  for (std::size_t i = 1; i < joy.size(); ++i) {
    ASSERT_EQ(Ms(joy[i].at - joy[i - 1].at), 10) << "joystick frame " << i;
  }
  for (std::size_t i = 1; i < beats.size(); ++i) {
    ASSERT_EQ(Ms(beats[i].at - beats[i - 1].at), 100) << "heartbeat " << i;
  }
  for (const SentFrame& f : joy) {
    EXPECT_EQ(f.frame.id, 0x02000100u);
    EXPECT_EQ(Decoded(f), (JoystickCommand{30, 10}));
  }
  EXPECT_EQ(rig.status().commands_sent, 200u);
  EXPECT_EQ(rig.drive->stats().heartbeats_sent, 20u);
  EXPECT_TRUE(rig.status().faults.empty()) << rig.status().detail;
}

TEST(RnetDriveTest, AnIrregularPumpKeepsTheGridWithoutBursts) {
  Rig rig;
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> step_ms(1, 9);
  const nav::Time start = rig.now();
  std::optional<nav::Time> next_tick;
  std::vector<nav::Time> calls;
  while (rig.now() < start + std::chrono::seconds(10)) {
    if (!next_tick || rig.now() >= *next_tick) {
      rig.drive->Send({.forward = 20, .turn = 0}, rig.now());
      next_tick = rig.now() + kTick;
    }
    rig.drive->Service(rig.now());
    calls.push_back(rig.now());
    rig.clock.Advance(milliseconds(step_ms(rng)));
  }
  const std::vector<SentFrame> joy = fake::JoystickFrames(rig.net.sent());
  // One frame per 10 ms slot of the grid that started with the first command.
  ASSERT_GE(joy.size(), 999u);
  ASSERT_LE(joy.size(), 1000u);
  for (std::size_t k = 0; k < joy.size(); ++k) {
    const nav::Time slot = start + milliseconds(10 * static_cast<int>(k));
    ASSERT_GE(joy[k].at, slot) << "frame " << k << " early";
    ASSERT_LT(joy[k].at - slot, milliseconds(10)) << "frame " << k << " more than a slot late";
    if (k > 0) {
      ASSERT_GT(joy[k].at, joy[k - 1].at) << "two frames in one call: a burst";
    }
  }
}

TEST(RnetDriveTest, APumpAsSlowAsTheTickSendsOneFramePerCallNotABurst) {
  Rig rig;
  rig.Run(milliseconds(1000), kTick, JoystickCommand{.forward = 50, .turn = 0});
  const std::vector<SentFrame> sent = rig.net.sent();
  EXPECT_EQ(fake::JoystickFrames(sent).size(), 10u);
  EXPECT_EQ(fake::Heartbeats(sent).size(), 10u);
}

TEST(RnetDriveTest, ANewCommandGoesOutInTheNextSlot) {
  Rig rig;
  rig.Run(milliseconds(95), milliseconds(1), JoystickCommand{.forward = 10, .turn = 0});
  const nav::Time change = rig.now();
  rig.drive->Send({.forward = -40, .turn = 25}, change);
  rig.Run(milliseconds(12));
  const std::vector<SentFrame> after =
      Between(fake::JoystickFrames(rig.net.sent()), change, change + milliseconds(12));
  ASSERT_FALSE(after.empty());
  EXPECT_LE(after.front().at - change, milliseconds(10));
  EXPECT_EQ(Decoded(after.front()), (JoystickCommand{-40, 25}));
}

// --- speed cap -----------------------------------------------------------------------------------

TEST(RnetDriveTest, DeflectionsAreClampedToTheSpeedCap) {
  RnetDriveOptions options = QuietBusOptions();
  options.speed_cap_percent = 40;
  Rig rig(options);
  auto last_frame_for = [&](JoystickCommand command) {
    rig.drive->Send(command, rig.now());
    rig.Run(milliseconds(10));
    return Decoded(fake::JoystickFrames(rig.net.sent()).back());
  };
  EXPECT_EQ(last_frame_for({100, -100}), (JoystickCommand{40, -40}));
  EXPECT_EQ(last_frame_for({-55, 41}), (JoystickCommand{-40, 40}));
  EXPECT_EQ(last_frame_for({30, -20}), (JoystickCommand{30, -20}));
  EXPECT_EQ(last_frame_for({1000, 0}), (JoystickCommand{40, 0}));
  EXPECT_EQ(rig.drive->stats().commands_clamped, 3u);
}

TEST(RnetDriveTest, ASpeedCapOfZeroNeverMovesTheChair) {
  RnetDriveOptions options = QuietBusOptions();
  options.speed_cap_percent = 0;
  Rig rig(options);
  rig.Run(milliseconds(500), milliseconds(1), JoystickCommand{.forward = 100, .turn = 100});
  const std::vector<SentFrame> joy = fake::JoystickFrames(rig.net.sent());
  ASSERT_EQ(joy.size(), 50u);
  for (const SentFrame& f : joy) EXPECT_EQ(Decoded(f), JoystickCommand{});
}

// --- fail-safe -----------------------------------------------------------------------------------

TEST(RnetDriveTest, WhenCommandsStopItSendsNeutralThenNothing) {
  Rig rig;
  rig.Run(milliseconds(1000), milliseconds(1), JoystickCommand{.forward = 45, .turn = 0});
  const nav::Time last = rig.last_send;
  rig.Run(milliseconds(3000));  // the tick thread stalled: no Send, the pump goes on
  const std::vector<SentFrame> sent = rig.net.sent();
  const std::vector<SentFrame> joy = fake::JoystickFrames(sent);

  for (const SentFrame& f : Between(joy, last, last + milliseconds(300))) {
    EXPECT_EQ(Decoded(f), (JoystickCommand{45, 0})) << Ms(f.at - last) << " ms";
  }
  const std::vector<SentFrame> neutral =
      Between(joy, last + milliseconds(301), last + milliseconds(500));
  EXPECT_GE(neutral.size(), 19u);
  for (const SentFrame& f : neutral) {
    EXPECT_EQ(Decoded(f), JoystickCommand{}) << Ms(f.at - last) << " ms";
  }
  // Then silence: neither joystick frames nor heartbeats, so the controller's own timeout holds.
  ASSERT_FALSE(sent.empty());
  EXPECT_LE(sent.back().at - last, milliseconds(500));
  EXPECT_EQ(Decoded(joy.back()), JoystickCommand{});
  EXPECT_EQ(rig.drive->tx_state(), RnetTxState::kSilent);
  EXPECT_EQ(rig.drive->stats().command_timeouts, 1u);
  // A controller that keeps the last value for 100 ms is at neutral from the timeout on.
  for (int ms : {310, 400, 600, 2000}) {
    EXPECT_EQ(fake::ControllerOutputAt(sent, last + milliseconds(ms), milliseconds(100)),
              JoystickCommand{})
        << ms << " ms";
  }

  // The tick comes back: frames resume at once with the new command.
  const nav::Time resume = rig.now();
  rig.Run(milliseconds(50), milliseconds(1), JoystickCommand{.forward = 20, .turn = 0});
  const std::vector<SentFrame> again =
      Between(fake::JoystickFrames(rig.net.sent()), resume, resume + milliseconds(50));
  ASSERT_EQ(again.size(), 5u);
  EXPECT_EQ(again.front().at, resume);
  EXPECT_EQ(Decoded(again.front()), (JoystickCommand{20, 0}));
}

TEST(RnetDriveTest, ATickLateByLessThanTheTimeoutKeepsDriving) {
  Rig rig;
  rig.Run(milliseconds(500), milliseconds(1), JoystickCommand{.forward = 45, .turn = 0});
  const nav::Time stall = rig.now();
  rig.Run(milliseconds(180));  // the tick after the one at 400 ms comes 280 ms late
  rig.Run(milliseconds(500), milliseconds(1), JoystickCommand{.forward = 45, .turn = 0});
  for (const SentFrame& f : Between(fake::JoystickFrames(rig.net.sent()), stall, rig.now())) {
    EXPECT_EQ(Decoded(f), (JoystickCommand{45, 0})) << Ms(f.at - stall) << " ms";
  }
  EXPECT_EQ(rig.drive->stats().command_timeouts, 0u);
}

TEST(RnetDriveTest, CloseSendsNeutralAndThenNothingEver) {
  Rig rig;
  rig.Run(milliseconds(300), milliseconds(1), JoystickCommand{.forward = 45, .turn = -30});
  const std::size_t before = rig.net.sent().size();
  rig.drive->Close();
  std::vector<SentFrame> sent = rig.net.sent();
  ASSERT_EQ(sent.size(), before + 1);
  EXPECT_EQ(Decoded(sent.back()), JoystickCommand{});
  rig.Run(milliseconds(1000), milliseconds(1), JoystickCommand{.forward = 45, .turn = 0});
  EXPECT_EQ(rig.net.sent().size(), before + 1);
  const DriveStatus s = rig.status();
  EXPECT_TRUE(HasFault(s, DriveFault::kLinkError));
  EXPECT_THAT(s.detail, HasSubstr("closed"));
  rig.drive->Close();  // idempotent
  EXPECT_EQ(rig.net.sent().size(), before + 1);
}

TEST(RnetDriveTest, DestructionSendsNeutral) {
  Rig rig;
  rig.Run(milliseconds(300), milliseconds(1), JoystickCommand{.forward = 45, .turn = 0});
  rig.drive.reset();
  const std::vector<SentFrame> sent = rig.net.sent();
  ASSERT_FALSE(sent.empty());
  EXPECT_EQ(Decoded(sent.back()), JoystickCommand{});
}

TEST(RnetDriveTest, NoEncoderFeedbackEver) {
  Rig rig;
  CanFrame distance;  // the power module's distance counter: still not wheel ticks
  distance.id = 0x1C300004;
  distance.extended = true;
  distance.dlc = 8;
  rig.net.InjectMany(distance, 5);
  rig.Run(milliseconds(200), milliseconds(1), JoystickCommand{.forward = 45, .turn = 0});
  EXPECT_FALSE(rig.drive->PollTicks(rig.now()).has_value());
  EXPECT_EQ(rig.drive->stats().frames_received, 5u);
}

// --- bad input: bus down, flooded, errors -------------------------------------------------------

TEST(RnetDriveTest, ABusThatCannotBeOpenedIsAFaultAndIsRetried) {
  nav::ManualClock clock(nav::TimeFromSeconds(50));
  FakeCanNetwork net(clock);
  net.SetOpenError("cannot open a CAN socket: Address family not supported by protocol");
  auto created = RnetDrive::Create(QuietBusOptions(), net.Opener(), clock.Now());
  ASSERT_TRUE(created.ok()) << "a bus that is down must not stop the process";
  std::unique_ptr<RnetDrive> drive = std::move(created).value();
  DriveStatus s = drive->status(clock.Now());
  EXPECT_FALSE(s.connected);
  ASSERT_TRUE(HasFault(s, DriveFault::kLinkError));
  EXPECT_THAT(s.detail, HasSubstr("can0"));
  EXPECT_THAT(s.detail, HasSubstr("Address family not supported"));
  for (int i = 0; i < 500; ++i) {
    if (i % 100 == 0) drive->Send({.forward = 50, .turn = 0}, clock.Now());
    drive->Service(clock.Now());
    clock.Advance(milliseconds(1));
  }
  EXPECT_TRUE(net.sent().empty());
  EXPECT_GT(drive->stats().frames_dropped, 0u);
  EXPECT_TRUE(HasFault(drive->status(clock.Now()), DriveFault::kLinkError));
  EXPECT_EQ(net.open_attempts(), 1);  // retries wait for reopen_interval_ms (1000)

  net.SetOpenError(std::nullopt);
  for (int i = 0; i < 700; ++i) {
    if (i % 100 == 0) drive->Send({.forward = 50, .turn = 0}, clock.Now());
    drive->Service(clock.Now());
    clock.Advance(milliseconds(1));
  }
  EXPECT_EQ(net.opens(), 1);
  EXPECT_EQ(drive->stats().reopens, 1u);
  EXPECT_FALSE(fake::JoystickFrames(net.sent()).empty());
  s = drive->status(clock.Now());
  EXPECT_TRUE(s.faults.empty()) << s.detail;
  EXPECT_TRUE(s.connected);
}

TEST(RnetDriveTest, AnInterfaceThatGoesDownIsAFaultUntilItIsBack) {
  Rig rig;
  rig.Run(milliseconds(200), milliseconds(1), JoystickCommand{.forward = 40, .turn = 0});
  ASSERT_TRUE(rig.status().faults.empty());
  rig.net.SetInterfaceDown(true);  // ENETDOWN on every read and write
  rig.Run(milliseconds(10), milliseconds(1), JoystickCommand{.forward = 40, .turn = 0});
  DriveStatus s = rig.status();
  ASSERT_TRUE(HasFault(s, DriveFault::kLinkError));
  EXPECT_THAT(s.detail, HasSubstr("Network is down"));
  EXPECT_FALSE(s.connected);
  // Reopening succeeds (a down interface still binds) but the next I/O fails again: the fault
  // holds at every tick while the interface is down.
  for (int i = 0; i < 25; ++i) {
    rig.Run(milliseconds(100), milliseconds(1), JoystickCommand{.forward = 40, .turn = 0});
    ASSERT_TRUE(HasFault(rig.status(), DriveFault::kLinkError)) << i;
  }
  EXPECT_GE(rig.net.opens(), 3);
  rig.net.SetInterfaceDown(false);
  const nav::Time up = rig.now();
  rig.Run(milliseconds(1100), milliseconds(1), JoystickCommand{.forward = 40, .turn = 0});
  s = rig.status();
  EXPECT_TRUE(s.faults.empty()) << s.detail;
  EXPECT_GE(Between(fake::JoystickFrames(rig.net.sent()), up, rig.now()).size(), 5u);
}

TEST(RnetDriveTest, AFullTransmitQueueIsAFloodedBusFault) {
  Rig rig;
  rig.Run(milliseconds(200), milliseconds(1), JoystickCommand{.forward = 40, .turn = 0});
  rig.net.SetTxQueueFull(true);
  const nav::Time full = rig.now();
  rig.Run(milliseconds(30), milliseconds(1), JoystickCommand{.forward = 40, .turn = 0});
  EXPECT_TRUE(rig.status().faults.empty()) << "a few dropped frames are jitter, not a fault";
  rig.Run(milliseconds(40), milliseconds(1), JoystickCommand{.forward = 40, .turn = 0});
  DriveStatus s = rig.status();
  ASSERT_TRUE(HasFault(s, DriveFault::kLinkError));
  EXPECT_THAT(s.detail, HasSubstr("flooded"));
  EXPECT_THAT(s.detail, HasSubstr("can0"));
  EXPECT_GE(rig.drive->stats().frames_dropped, 6u);
  EXPECT_GE(s.link_errors, 6u);
  EXPECT_TRUE(Between(rig.net.sent(), full, rig.now()).empty());

  rig.net.SetTxQueueFull(false);
  const nav::Time freed = rig.now();
  rig.Run(milliseconds(20), milliseconds(1), JoystickCommand{.forward = 40, .turn = 0});
  EXPECT_TRUE(rig.status().faults.empty()) << rig.status().detail;
  // The dropped frames are not sent late: no burst after the queue drains.
  EXPECT_LE(Between(fake::JoystickFrames(rig.net.sent()), freed, rig.now()).size(), 2u);
}

TEST(RnetDriveTest, ErrorFramesAreAFaultForTheHoldTime) {
  Rig rig;
  rig.Run(milliseconds(100), milliseconds(1), JoystickCommand{.forward = 40, .turn = 0});
  rig.net.Inject(CanErrorReport{kCanErrorNoAck});
  rig.Run(milliseconds(10), milliseconds(1), JoystickCommand{.forward = 40, .turn = 0});
  DriveStatus s = rig.status();
  ASSERT_TRUE(HasFault(s, DriveFault::kLinkError));
  EXPECT_THAT(s.detail, HasSubstr("no acknowledgement"));
  rig.Run(milliseconds(600), milliseconds(1), JoystickCommand{.forward = 40, .turn = 0});
  EXPECT_TRUE(rig.status().faults.empty()) << rig.status().detail;
  // Informational reports are counted, not faults.
  rig.net.Inject(CanErrorReport{kCanErrorLostArbitration | kCanErrorWarning});
  rig.Run(milliseconds(10), milliseconds(1), JoystickCommand{.forward = 40, .turn = 0});
  EXPECT_TRUE(rig.status().faults.empty()) << rig.status().detail;
  EXPECT_EQ(rig.drive->stats().error_frames, 2u);
  EXPECT_GE(rig.status().link_errors, 2u);
}

TEST(RnetDriveTest, BusOffHoldsUntilTheControllerRestarts) {
  Rig rig;
  rig.Run(milliseconds(100), milliseconds(1), JoystickCommand{.forward = 40, .turn = 0});
  rig.net.Inject(CanErrorReport{kCanErrorBusOff});
  rig.Run(milliseconds(2000), milliseconds(1), JoystickCommand{.forward = 40, .turn = 0});
  DriveStatus s = rig.status();
  ASSERT_TRUE(HasFault(s, DriveFault::kLinkError));
  EXPECT_THAT(s.detail, HasSubstr("bus-off"));
  rig.net.Inject(CanErrorReport{kCanErrorRestarted});
  rig.Run(milliseconds(10), milliseconds(1), JoystickCommand{.forward = 40, .turn = 0});
  EXPECT_TRUE(rig.status().faults.empty()) << rig.status().detail;
}

TEST(RnetDriveTest, AnotherJoystickOnOurIdIsAFault) {
  Rig rig;
  rig.Run(milliseconds(100), milliseconds(1), JoystickCommand{.forward = 40, .turn = 0});
  rig.net.Inject(EncodeJoystick(JoystickId(2), {}));  // another module's id: fine
  rig.Run(milliseconds(10), milliseconds(1), JoystickCommand{.forward = 40, .turn = 0});
  EXPECT_TRUE(rig.status().faults.empty()) << rig.status().detail;
  rig.net.Inject(EncodeJoystick(rig.drive->joystick_id(), {}));
  rig.Run(milliseconds(10), milliseconds(1), JoystickCommand{.forward = 40, .turn = 0});
  const DriveStatus s = rig.status();
  ASSERT_TRUE(HasFault(s, DriveFault::kLinkError));
  EXPECT_THAT(s.detail, HasSubstr("another node sends joystick frames"));
  EXPECT_THAT(s.detail, HasSubstr("02000100"));
  EXPECT_EQ(rig.drive->stats().foreign_joystick_frames, 1u);
}

TEST(RnetDriveTest, SilenceOfEveryOtherNodeIsBoardSilent) {
  RnetDriveOptions options;  // bus_silent_timeout_ms 1500
  Rig rig(options);
  rig.Run(milliseconds(100), milliseconds(1), JoystickCommand{.forward = 0, .turn = 0});
  DriveStatus s = rig.status();
  ASSERT_TRUE(HasFault(s, DriveFault::kBoardSilent));
  EXPECT_THAT(s.detail, HasSubstr("yet"));
  EXPECT_FALSE(s.connected);
  CanFrame pm_heartbeat;  // the power module, about once a second
  pm_heartbeat.id = kPowerModuleHeartbeatIdBase;
  pm_heartbeat.extended = true;
  pm_heartbeat.dlc = 1;
  pm_heartbeat.data[0] = 0xC0;
  rig.net.Inject(pm_heartbeat);
  rig.Run(milliseconds(10), milliseconds(1), JoystickCommand{.forward = 0, .turn = 0});
  s = rig.status();
  EXPECT_TRUE(s.faults.empty()) << s.detail;
  EXPECT_TRUE(s.connected);
  rig.Run(milliseconds(1600), milliseconds(1), JoystickCommand{.forward = 0, .turn = 0});
  s = rig.status();
  ASSERT_TRUE(HasFault(s, DriveFault::kBoardSilent));
  EXPECT_THAT(s.detail, HasSubstr("timeout 1500 ms"));
}

TEST(RnetDriveTest, AFloodOfReceivedFramesIsReadInBoundedChunks) {
  Rig rig;
  CanFrame noise;
  noise.id = 0x1;  // the highest priority there is
  rig.net.InjectMany(noise, 100000);
  rig.drive->Send({.forward = 30, .turn = 0}, rig.now());
  rig.drive->Service(rig.now());
  EXPECT_EQ(rig.net.pending_rx(), 100000u - 256u);
  EXPECT_EQ(fake::JoystickFrames(rig.net.sent()).size(), 1u) << "the pump still transmits";
  rig.Run(milliseconds(500), milliseconds(1), JoystickCommand{.forward = 30, .turn = 0});
  EXPECT_EQ(rig.net.pending_rx(), 0u);
  EXPECT_EQ(fake::JoystickFrames(rig.net.sent()).size(), 50u);
}

// --- the pump thread, in real time -------------------------------------------------------------

std::unique_ptr<RnetDriveThread> StartThread(FakeCanNetwork& net) {
  auto created = RnetDrive::Create(QuietBusOptions(), net.Opener(), nav::WallClock().Now());
  EXPECT_TRUE(created.ok());
  return std::make_unique<RnetDriveThread>(std::move(created).value());
}

TEST(RnetDriveThreadTest, PacesFramesAndSendsNeutralWhenDestroyed) {
  nav::WallClock clock;
  FakeCanNetwork net(clock);
  std::unique_ptr<RnetDriveThread> drive = StartThread(net);
  for (int i = 0; i < 6; ++i) {  // 0.6 s of the 10 Hz tick
    drive->Send({.forward = 40, .turn = 0}, clock.Now());
    std::this_thread::sleep_for(kTick);
  }
  EXPECT_FALSE(drive->PollTicks(clock.Now()).has_value());
  drive.reset();
  const std::vector<SentFrame> sent = net.sent();
  const std::vector<SentFrame> joy = fake::JoystickFrames(sent);
  // Loose bounds: a loaded machine may be late, never wrong.
  ASSERT_GE(joy.size(), 20u);
  EXPECT_LE(joy.size(), 62u);
  EXPECT_GE(fake::Heartbeats(sent).size(), 2u);
  EXPECT_LE(fake::Heartbeats(sent).size(), 7u);
  std::vector<std::int64_t> gaps_us;
  for (std::size_t i = 1; i + 1 < joy.size(); ++i) {
    gaps_us.push_back(
        std::chrono::duration_cast<std::chrono::microseconds>(joy[i].at - joy[i - 1].at).count());
    EXPECT_EQ(Decoded(joy[i]), (JoystickCommand{40, 0}));
  }
  std::nth_element(gaps_us.begin(), gaps_us.begin() + gaps_us.size() / 2, gaps_us.end());
  const std::int64_t median_us = gaps_us[gaps_us.size() / 2];
  EXPECT_GE(median_us, 9000);
  EXPECT_LE(median_us, 15000);
  EXPECT_EQ(Decoded(joy.back()), JoystickCommand{});  // the destructor's neutral frame
  std::this_thread::sleep_for(milliseconds(30));
  EXPECT_EQ(net.sent().size(), sent.size());
}

TEST(RnetDriveThreadTest, AStalledTickLetsThePumpGoNeutralThenSilent) {
  nav::WallClock clock;
  FakeCanNetwork net(clock);
  std::unique_ptr<RnetDriveThread> drive = StartThread(net);
  drive->Send({.forward = 40, .turn = 0}, clock.Now());
  const nav::Time last = clock.Now();
  std::this_thread::sleep_for(milliseconds(800));  // timeout 300 + neutral 200, then silence
  const std::vector<SentFrame> sent = net.sent();
  EXPECT_EQ(drive->tx_state(), RnetTxState::kSilent);
  const std::vector<SentFrame> joy = fake::JoystickFrames(sent);
  ASSERT_GE(joy.size(), 10u);
  EXPECT_EQ(Decoded(joy.front()), (JoystickCommand{40, 0}));
  EXPECT_EQ(Decoded(joy.back()), JoystickCommand{});
  EXPECT_LE(sent.back().at - last, milliseconds(500) + milliseconds(50));
  for (const SentFrame& f : Between(joy, last + milliseconds(301), clock.Now())) {
    EXPECT_EQ(Decoded(f), JoystickCommand{}) << Ms(f.at - last) << " ms";
  }
}

}  // namespace
}  // namespace autochair::hw::rnet
