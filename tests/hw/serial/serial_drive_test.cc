#include "hw/serial/serial_drive.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "nav/core/clock.h"
#include "tests/hw/serial/fake_board.h"

namespace autochair::hw::serial {
namespace {

using fake::Eventually;
using fake::FakeBoard;
using fake::FakeBoardOptions;
using std::chrono::milliseconds;
using ::testing::HasSubstr;

nav::Time Now() { return nav::WallClock().Now(); }

bool HasFault(const DriveStatus& status, DriveFault fault) {
  return std::find(status.faults.begin(), status.faults.end(), fault) != status.faults.end();
}

SerialDriveOptions OptionsFor(const FakeBoard& board) {
  SerialDriveOptions options;
  options.device = board.device_path();
  options.reopen_interval_ms = 50;
  return options;
}

std::unique_ptr<SerialDrive> OpenDrive(const SerialDriveOptions& options) {
  nav::Result<std::unique_ptr<SerialDrive>> drive = SerialDrive::Open(options);
  EXPECT_TRUE(drive.ok()) << drive.status().ToString();
  return drive.ok() ? std::move(drive).value() : nullptr;
}

// Collects every tick report while polling in real time.
class TickLog {
 public:
  explicit TickLog(SerialDrive& drive) : drive_(drive) {}
  void Poll() {
    const nav::Time now = Now();
    if (std::optional<WheelTicks> t = drive_.PollTicks(now)) {
      EXPECT_LE(t->stamp, now);
      if (!all_.empty()) {
        EXPECT_GE(t->stamp, all_.back().stamp);
      }
      all_.push_back(*t);
    }
  }
  // Polls until the newest report has these counts.
  ::testing::AssertionResult WaitFor(std::int64_t left, std::int64_t right) {
    const bool reached = Eventually([&] {
      Poll();
      return !all_.empty() && all_.back().left == left && all_.back().right == right;
    });
    if (reached) return ::testing::AssertionSuccess();
    if (all_.empty()) return ::testing::AssertionFailure() << "no ticks at all";
    return ::testing::AssertionFailure()
           << "newest ticks " << all_.back().left << ", " << all_.back().right;
  }
  const std::vector<WheelTicks>& all() const { return all_; }

 private:
  SerialDrive& drive_;
  std::vector<WheelTicks> all_;
};

bool PollUntil(SerialDrive& drive, const std::function<bool(const DriveStatus&)>& condition) {
  return Eventually([&] {
    const nav::Time now = Now();
    drive.PollTicks(now);
    return condition(drive.status(now));
  });
}

bool Healthy(const DriveStatus& s) { return s.connected && s.faults.empty(); }

struct Rig {
  std::unique_ptr<FakeBoard> board;
  std::unique_ptr<SerialDrive> drive;
};

Rig StartRig(FakeBoardOptions board_options = {}) {
  Rig rig;
  rig.board = FakeBoard::Create(board_options);
  if (!rig.board) {
    ADD_FAILURE() << "no pseudo-terminal";
    return rig;
  }
  rig.board->Start();
  rig.drive = OpenDrive(OptionsFor(*rig.board));
  return rig;
}

// Every key once, the documented defaults, and the combinations Validate refuses.
struct KeyCollector {
  std::vector<std::string> keys;
  template <class T>
  void Field(const char* key, T&, const char*, nav::Range = {}) {
    keys.push_back(key);
  }
  template <class T, class A>
  void OneOf(const char* key, T&, const char*, std::initializer_list<A>) {
    keys.push_back(key);
  }
};

TEST(SerialDriveOptionsTest, NamesEveryFieldAndDefaultsToTheBoardContract) {
  SerialDriveOptions options;
  KeyCollector keys;
  options.VisitFields(keys);
  EXPECT_THAT(keys.keys, ::testing::ElementsAre("device", "baud", "command_period_ms",
                                                "board_timeout_ms", "reopen_interval_ms"));
  EXPECT_EQ(options.board_timeout_ms, 300);
  EXPECT_EQ(options.command_period_ms, 100);
  EXPECT_EQ(options.baud, 115200);
  EXPECT_TRUE(options.Validate().ok());
}

TEST(SerialDriveOptionsTest, RejectsBadCombinationsNamingTheKey) {
  SerialDriveOptions slow;
  slow.command_period_ms = 200;  // one lost frame would trip the 300 ms board watchdog
  EXPECT_THAT(slow.Validate().message(), HasSubstr("command_period_ms"));
  SerialDriveOptions odd_baud;
  odd_baud.baud = 12345;
  EXPECT_THAT(odd_baud.Validate().message(), HasSubstr("baud"));
  SerialDriveOptions no_device;
  no_device.device = "";
  EXPECT_THAT(no_device.Validate().message(), HasSubstr("device"));
  EXPECT_EQ(SerialDrive::Open(slow).status().code(), "invalid_config");
}

TEST(SerialDriveTest, OpeningAMissingDeviceNamesIt) {
  SerialDriveOptions options;
  options.device = "/dev/autochair-no-such-tty";
  nav::Result<std::unique_ptr<SerialDrive>> drive = SerialDrive::Open(options);
  ASSERT_FALSE(drive.ok());
  EXPECT_EQ(drive.status().code(), "serial_open_failed");
  EXPECT_THAT(drive.status().message(), HasSubstr("/dev/autochair-no-such-tty"));
}

TEST(SerialDriveTest, OpeningSomethingThatIsNotASerialPortNamesIt) {
  SerialDriveOptions options;
  options.device = "/dev/null";
  nav::Result<std::unique_ptr<SerialDrive>> drive = SerialDrive::Open(options);
  ASSERT_FALSE(drive.ok());
  EXPECT_EQ(drive.status().code(), "serial_config_failed");
  EXPECT_THAT(drive.status().message(), HasSubstr("/dev/null"));
}

TEST(SerialDriveTest, SendsCommandsTheBoardDecodesAndApplies) {
  Rig rig = StartRig();
  ASSERT_TRUE(rig.drive);
  const std::vector<JoystickCommand> sent = {{40, -30}, {100, 100}, {-100, 0}, {150, -200}};
  for (std::size_t i = 0; i < sent.size(); ++i) {
    rig.drive->Send(sent[i], Now());
    ASSERT_TRUE(Eventually([&] { return rig.board->commands().size() == i + 1; }));
  }
  const std::vector<fake::ReceivedCommand> got = rig.board->commands();
  EXPECT_EQ(got[0].command, (Command{40, -30}));
  EXPECT_EQ(got[1].command, (Command{100, 100}));
  EXPECT_EQ(got[2].command, (Command{-100, 0}));
  EXPECT_EQ(got[3].command, (Command{100, -100}));  // clamped to full scale
  for (std::size_t i = 1; i < got.size(); ++i) {
    EXPECT_EQ(static_cast<std::uint8_t>(got[i].seq - got[i - 1].seq), 1) << i;
  }
  const fake::BoardOutput output = rig.board->output();
  EXPECT_FALSE(output.watchdog_expired);
  EXPECT_EQ(output.forward, 100);
  EXPECT_EQ(output.turn, -100);
  EXPECT_EQ(rig.board->rx_stats().errors(), 0u);
  EXPECT_EQ(rig.drive->status(Now()).commands_sent, 4u);
}

TEST(SerialDriveTest, AnUnchangedCommandIsNotWrittenFasterThanTwicePerPeriod) {
  Rig rig = StartRig();
  ASSERT_TRUE(rig.drive);
  const nav::Time t0 = nav::TimeFromSeconds(50);
  rig.drive->Send({20, 0}, t0);
  rig.drive->Send({20, 0}, t0 + milliseconds(10));  // coalesced
  rig.drive->Send({20, 0}, t0 + milliseconds(50));  // half a period later: written
  rig.drive->Send({21, 0}, t0 + milliseconds(51));  // changed: written at once
  const SerialDriveStats stats = rig.drive->stats();
  EXPECT_EQ(stats.commands_sent, 3u);
  EXPECT_EQ(stats.commands_coalesced, 1u);
  ASSERT_TRUE(Eventually([&] { return rig.board->commands().size() == 3; }));
  EXPECT_EQ(rig.board->commands().back().command, (Command{21, 0}));
}

TEST(SerialDriveTest, TicksFromTheBoardReachPollTicks) {
  Rig rig = StartRig();
  ASSERT_TRUE(rig.drive);
  TickLog log(*rig.drive);
  rig.board->SetTicks(1234, -567);
  ASSERT_TRUE(log.WaitFor(1234, -567));
  rig.board->SetTicks(1300, -500);
  ASSERT_TRUE(log.WaitFor(1300, -500));
  EXPECT_LT(Now() - log.all().back().stamp, std::chrono::seconds(1));
  EXPECT_TRUE(PollUntil(*rig.drive, Healthy));
  EXPECT_EQ(rig.drive->status(Now()).link_errors, 0u);
}

TEST(SerialDriveTest, CountersAndBoardClockCarryAcrossTheirWrap) {
  FakeBoardOptions board_options;
  board_options.uptime_start_ms = 0xFFFFFFFFu - 150;  // the board clock wraps 150 ms in
  Rig rig = StartRig(board_options);
  ASSERT_TRUE(rig.drive);
  TickLog log(*rig.drive);
  constexpr std::int32_t kMax = std::numeric_limits<std::int32_t>::max();
  constexpr std::int32_t kMin = std::numeric_limits<std::int32_t>::min();
  rig.board->SetTicks(kMax - 10, kMin + 10);
  ASSERT_TRUE(log.WaitFor(kMax - 10, kMin + 10));
  // 16 ticks forward on the left and 16 back on the right, both across the int32 wrap.
  rig.board->SetTicks(kMin + 5, kMax - 5);
  ASSERT_TRUE(log.WaitFor(std::int64_t{kMax} + 6, std::int64_t{kMin} - 6));
  // Past the board clock's wrap: not mistaken for a reboot.
  const auto until = std::chrono::steady_clock::now() + milliseconds(400);
  Eventually([&] {
    log.Poll();
    return std::chrono::steady_clock::now() > until;
  });
  EXPECT_EQ(rig.drive->stats().board_restarts, 0u);
  EXPECT_EQ(log.all().back().left, std::int64_t{kMax} + 6);
}

TEST(SerialDriveTest, ABoardFaultSurfacesInStatusUntilCleared) {
  Rig rig = StartRig();
  ASSERT_TRUE(rig.drive);
  ASSERT_TRUE(PollUntil(*rig.drive, Healthy));
  rig.board->SetFault(static_cast<std::uint8_t>(FaultCode::kMotorOvercurrent), 250);
  ASSERT_TRUE(PollUntil(*rig.drive,
                        [](const DriveStatus& s) { return HasFault(s, DriveFault::kBoardFault); }));
  const DriveStatus faulted = rig.drive->status(Now());
  EXPECT_THAT(faulted.detail, HasSubstr("motor_overcurrent"));
  EXPECT_THAT(faulted.detail, HasSubstr("250"));
  ASSERT_TRUE(rig.drive->stats().fault_report.has_value());
  EXPECT_EQ(rig.drive->stats().fault_report->detail, 250);
  rig.board->SetFault(0, 0);
  EXPECT_TRUE(PollUntil(*rig.drive, Healthy));
}

// The host's clock is handed in, so the timeout is checked exactly, whatever the machine's load.
TEST(SerialDriveTest, ASilentBoardIsReportedAfterTheTimeoutAndClearsWhenItTalks) {
  Rig rig = StartRig();
  ASSERT_TRUE(rig.drive);
  const nav::Time t = nav::TimeFromSeconds(100);
  EXPECT_THAT(rig.drive->status(t).detail, HasSubstr("yet"));
  EXPECT_TRUE(HasFault(rig.drive->status(t), DriveFault::kBoardSilent));
  ASSERT_TRUE(Eventually([&] {
    rig.drive->PollTicks(t);
    return rig.drive->status(t).connected;
  }));
  rig.board->SetSilent(true);
  // Read what was already on its way, all at t: until nothing has come for 200 ms.
  std::uint64_t frames = rig.drive->stats().decoder.frames;
  auto quiet_since = std::chrono::steady_clock::now();
  ASSERT_TRUE(Eventually([&] {
    rig.drive->PollTicks(t);
    const std::uint64_t now_frames = rig.drive->stats().decoder.frames;
    if (now_frames != frames) quiet_since = std::chrono::steady_clock::now();
    frames = now_frames;
    return std::chrono::steady_clock::now() - quiet_since > milliseconds(200);
  }));
  EXPECT_TRUE(rig.drive->status(t + milliseconds(300)).faults.empty());
  const DriveStatus silent = rig.drive->status(t + milliseconds(301));
  EXPECT_FALSE(silent.connected);
  EXPECT_EQ(silent.faults, std::vector<DriveFault>{DriveFault::kBoardSilent});
  EXPECT_THAT(silent.detail, HasSubstr(rig.board->device_path()));
  EXPECT_THAT(silent.detail, HasSubstr("timeout 300 ms"));
  EXPECT_FALSE(rig.drive->PollTicks(t + milliseconds(400)).has_value());
  EXPECT_TRUE(HasFault(rig.drive->status(t + milliseconds(400)), DriveFault::kBoardSilent));

  rig.board->SetSilent(false);
  const nav::Time later = t + milliseconds(500);
  EXPECT_TRUE(Eventually([&] {
    rig.drive->PollTicks(later);
    return rig.drive->status(later).faults.empty();
  }));
}

TEST(SerialDriveTest, SurvivesLostBytesBadChecksumsAndGarbageOnTheWire) {
  Rig rig = StartRig();
  ASSERT_TRUE(rig.drive);
  TickLog log(*rig.drive);
  ASSERT_TRUE(log.WaitFor(0, 0));
  const std::uint64_t errors_before = rig.drive->status(Now()).link_errors;
  constexpr int kEpisodes = 12;
  for (int k = 1; k <= kEpisodes; ++k) {
    rig.board->SetTicks(100 * k, 100 * k);
    if (k % 3 == 0) rig.board->CorruptNextFrames(2);
    if (k % 3 == 1) rig.board->DropBytesOfNextFrames(2, 4);
    if (k % 3 == 2) rig.board->SendRaw({0x00, 0xA5, 0x5A, 0x82, 0x17, 0xFF, 0x42});
    ASSERT_TRUE(log.WaitFor(100 * k, 100 * k)) << "episode " << k;
  }
  // A damaged frame never passes for a good one: every count seen is one the board really sent.
  for (const WheelTicks& t : log.all()) {
    EXPECT_EQ(t.left % 100, 0);
    EXPECT_EQ(t.left, t.right);
  }
  // The last episode's damage may still be on its way.
  EXPECT_TRUE(PollUntil(*rig.drive, [&](const DriveStatus& s) {
    return s.link_errors - errors_before >= std::uint64_t{kEpisodes};
  }));
  const SerialDriveStats stats = rig.drive->stats();
  EXPECT_GE(stats.decoder.crc_errors, 1u);
  EXPECT_GE(stats.decoder.header_errors, 1u);
  EXPECT_GE(stats.decoder.garbage_runs, 1u);
  EXPECT_TRUE(PollUntil(*rig.drive, Healthy));
}

TEST(SerialDriveTest, AnUnpluggedDeviceIsALinkErrorNamingIt) {
  Rig rig = StartRig();
  ASSERT_TRUE(rig.drive);
  ASSERT_TRUE(PollUntil(*rig.drive, Healthy));
  rig.board->Unplug();
  ASSERT_TRUE(PollUntil(*rig.drive,
                        [](const DriveStatus& s) { return HasFault(s, DriveFault::kLinkError); }));
  const DriveStatus s = rig.drive->status(Now());
  EXPECT_FALSE(s.connected);
  EXPECT_THAT(s.detail, HasSubstr(rig.board->device_path()));
  EXPECT_GE(s.link_errors, 1u);
  rig.drive->Send({10, 0}, Now());
  EXPECT_GE(rig.drive->stats().commands_dropped, 1u);
}

TEST(SerialDriveTest, ReopensWhenTheDeviceComesBackAndKeepsTheCountsContinuous) {
  // A udev-style symlink that can be pointed at the new pseudo-terminal, removed on any exit.
  struct TempDir {
    std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("autochair_serial_" + std::to_string(getpid()));
    TempDir() { std::filesystem::create_directories(path); }
    ~TempDir() { std::filesystem::remove_all(path); }
  } dir;
  const std::filesystem::path link = dir.path / "drive";
  std::filesystem::remove(link);

  auto first = FakeBoard::Create();
  ASSERT_TRUE(first);
  first->Start();
  std::filesystem::create_symlink(first->device_path(), link);
  SerialDriveOptions options = OptionsFor(*first);
  options.device = link.string();
  std::unique_ptr<SerialDrive> drive = OpenDrive(options);
  ASSERT_TRUE(drive);
  TickLog log(*drive);
  first->SetTicks(500, 700);
  ASSERT_TRUE(log.WaitFor(500, 700));

  first->Unplug();
  ASSERT_TRUE(
      PollUntil(*drive, [](const DriveStatus& s) { return HasFault(s, DriveFault::kLinkError); }));

  auto second = FakeBoard::Create();  // the adapter is back, the board's counters start at 0
  ASSERT_TRUE(second);
  second->Start();
  std::filesystem::remove(link);
  std::filesystem::create_symlink(second->device_path(), link);
  ASSERT_TRUE(PollUntil(*drive, Healthy));
  EXPECT_EQ(drive->stats().reopens, 1u);
  // The first report of the new board sets the new base: it does not move the counts.
  const std::size_t before = log.all().size();
  ASSERT_TRUE(Eventually([&] {
    log.Poll();
    return log.all().size() > before;
  }));
  EXPECT_EQ(log.all().back().left, 500);
  EXPECT_EQ(log.all().back().right, 700);
  second->SetTicks(40, -60);
  EXPECT_TRUE(log.WaitFor(540, 640));
  drive->Send({5, 5}, Now());
  EXPECT_TRUE(Eventually([&] { return second->commands().size() == 1; }));
}

TEST(SerialDriveTest, ABoardRebootDoesNotLookLikeMotion) {
  Rig rig = StartRig();
  ASSERT_TRUE(rig.drive);
  TickLog log(*rig.drive);
  rig.board->SetTicks(1000, 2000);
  ASSERT_TRUE(log.WaitFor(1000, 2000));
  const std::size_t first = log.all().size() - 1;
  // Let the board's clock run so the reboot takes it visibly backwards.
  ASSERT_TRUE(Eventually([&] {
    log.Poll();
    return rig.drive->stats().board_status && rig.drive->stats().board_status->uptime_ms > 200;
  }));
  rig.board->Reboot();  // counters restart at 0
  ASSERT_TRUE(Eventually([&] {
    log.Poll();
    return rig.drive->stats().board_restarts == 1;
  }));
  // The rebooted board's first report sets the new base.
  const std::size_t before = log.all().size();
  ASSERT_TRUE(Eventually([&] {
    log.Poll();
    return log.all().size() > before;
  }));
  EXPECT_EQ(log.all().back().left, 1000);
  rig.board->SetTicks(30, 30);
  EXPECT_TRUE(log.WaitFor(1030, 2030));
  for (std::size_t i = first; i < log.all().size(); ++i) {
    EXPECT_GE(log.all()[i].left, 1000) << i;
    EXPECT_GE(log.all()[i].right, 2000) << i;
  }
}

TEST(SerialDriveTest, ReportsCommandsThatNeverReachTheBoard) {
  Rig rig = StartRig();
  ASSERT_TRUE(rig.drive);
  rig.board->SetDeaf(true);  // its receive line is cut: it still talks, it hears nothing
  auto sending = [&](const DriveStatus& s) {
    rig.drive->Send({30, 0}, Now());
    return HasFault(s, DriveFault::kLinkError);
  };
  ASSERT_TRUE(PollUntil(*rig.drive, sending));
  EXPECT_THAT(rig.drive->status(Now()).detail, HasSubstr("receives no commands"));
  rig.board->SetDeaf(false);
  EXPECT_TRUE(PollUntil(*rig.drive, [&](const DriveStatus& s) {
    rig.drive->Send({30, 0}, Now());
    return Healthy(s);
  }));
}

// The host side of the fail-safe: only Send writes commands, so a tick thread that stops
// sending (stalled, or busy only polling) lets the board's watchdog stop the chair.
TEST(SerialDriveTest, NeverSendsACommandOnItsOwn) {
  Rig rig = StartRig();
  ASSERT_TRUE(rig.drive);
  rig.drive->Send({60, 20}, Now());
  ASSERT_TRUE(Eventually([&] { return rig.board->output().forward == 60; }));
  const std::size_t sent = rig.board->commands().size();
  ASSERT_TRUE(Eventually([&] {
    const nav::Time now = Now();
    rig.drive->PollTicks(now);
    (void)rig.drive->status(now);
    return rig.board->output().watchdog_expired;
  }));
  EXPECT_EQ(rig.board->output().forward, 0);
  EXPECT_EQ(rig.board->output().turn, 0);
  EXPECT_EQ(rig.board->commands().size(), sent);
}

TEST(SerialDriveTest, AnOrderlyShutdownSendsNeutral) {
  Rig rig = StartRig();
  ASSERT_TRUE(rig.drive);
  rig.drive->Send({70, -10}, Now());
  ASSERT_TRUE(Eventually([&] { return rig.board->output().forward == 70; }));
  rig.drive.reset();
  ASSERT_TRUE(Eventually([&] { return rig.board->commands().back().command == Command{}; }));
  EXPECT_FALSE(rig.board->output().watchdog_expired);  // stopped by the command, not the timeout
  EXPECT_EQ(rig.board->output().forward, 0);
}

// Kills a child process that drives through the board at 10+ Hz.
class ChildGuard {
 public:
  explicit ChildGuard(pid_t pid) : pid_(pid) {}
  ~ChildGuard() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  void Release() { pid_ = -1; }

 private:
  pid_t pid_;
};

[[noreturn]] void DriveForwardUntilKilled(const std::string& device) {
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  SerialDriveOptions options;
  options.device = device;
  nav::Result<std::unique_ptr<SerialDrive>> drive = SerialDrive::Open(options);
  if (!drive.ok()) _exit(2);
  nav::WallClock clock;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < give_up) {
    (*drive)->Send({60, -20}, clock.Now());
    (*drive)->PollTicks(clock.Now());
    usleep(20000);
  }
  _exit(3);
}

// The process is killed mid-drive: it can send nothing more, and the board's own watchdog must
// stop the chair. The fake board applies the watchdog the firmware has (hw/README.md).
TEST(SerialDriveTest, AKilledHostIsStoppedByTheBoardWatchdog) {
  auto board = FakeBoard::Create();
  ASSERT_TRUE(board);
  // Fork before the board's thread exists: the child must not inherit a half-held lock.
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) DriveForwardUntilKilled(board->device_path());
  ChildGuard guard(pid);
  board->Start();
  ASSERT_TRUE(Eventually([&] {
    const fake::BoardOutput o = board->output();
    return !o.watchdog_expired && o.forward == 60 && o.turn == -20;
  }));

  ASSERT_EQ(kill(pid, SIGKILL), 0);
  int wstatus = 0;
  ASSERT_EQ(waitpid(pid, &wstatus, 0), pid);
  guard.Release();
  EXPECT_TRUE(WIFSIGNALED(wstatus));

  EXPECT_TRUE(Eventually([&] { return board->output().watchdog_expired; }));
  EXPECT_EQ(board->output().forward, 0);
  EXPECT_EQ(board->output().turn, 0);
  // Nothing told the board to stop: its last command still asked for motion.
  const std::vector<fake::ReceivedCommand> commands = board->commands();
  ASSERT_FALSE(commands.empty());
  EXPECT_EQ(commands.back().command, (Command{60, -20}));
}

}  // namespace
}  // namespace autochair::hw::serial
