// `autochaird doctor` as a technician runs it: the simulated chair (everything ok), then one
// broken piece at a time — a recording folder that is not there, a serial board that is not
// plugged in, an R-net bus that is down, a data folder that cannot be written, a damaged
// database — each a failed check with a hint, never a crash; and a board on a pseudo-terminal
// that must receive nothing but neutral commands.
#include "server/app/doctor.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hw/replay/recording.h"
#include "maps/database.h"
#include "maps/migration.h"
#include "nav/core/camera_model.h"
#include "tests/hw/serial/fake_board.h"

namespace autochair::server {
namespace {

namespace fs = std::filesystem;
using ::testing::AnyOf;
using ::testing::HasSubstr;
using ::testing::Not;

class DoctorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::path(::testing::TempDir()) /
            ("doctor_test_" +
             std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(root_);
    fs::create_directories(root_ / "data");
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(root_, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(root_, ec);
  }

  int Run(std::vector<std::string> args) {
    args.insert(args.begin(), "doctor");
    out_.str("");
    err_.str("");
    return DoctorCommand(args, out_, err_);
  }
  // Runs with --json and returns the parsed object (null JSON when it does not parse).
  nlohmann::json RunJson(std::vector<std::string> args, int* code) {
    args.push_back("--json");
    *code = Run(std::move(args));
    return nlohmann::json::parse(out_.str(), nullptr, false);
  }
  std::string WriteConfig(const std::string& text) {
    const fs::path path = root_ / "chair.json";
    std::ofstream(path) << text;
    return path.string();
  }
  static const nlohmann::json& Check(const nlohmann::json& report, const std::string& name) {
    static const nlohmann::json kNone;
    for (const auto& c : report["checks"]) {
      if (c["name"] == name) return c;
    }
    ADD_FAILURE() << "no check " << name;
    return kNone;
  }
  std::string DataDir() const { return (root_ / "data").string(); }

  fs::path root_;
  std::ostringstream out_, err_;
};

TEST_F(DoctorTest, EmbeddedDefaultIsAllOkAtTenHertz) {
  int code = -1;
  const nlohmann::json report = RunJson({"--data-dir", DataDir(), "--seconds", "1"}, &code);
  ASSERT_FALSE(report.is_discarded()) << out_.str();
  EXPECT_EQ(code, 0) << out_.str() << err_.str();
  EXPECT_EQ(report["ok"], true);
  ASSERT_EQ(report["checks"].size(), 5u);
  const std::vector<std::string> names = {"config", "camera", "drive", "storage", "clock"};
  for (std::size_t i = 0; i < names.size(); ++i) {
    const nlohmann::json& c = report["checks"][i];
    EXPECT_EQ(c["name"], names[i]);
    for (const char* key : {"name", "status", "detail", "hint", "metrics"}) {
      EXPECT_TRUE(c.contains(key)) << names[i] << " lacks " << key;
    }
  }
  for (const char* name : {"config", "camera", "drive", "storage"}) {
    EXPECT_EQ(Check(report, name)["status"], "ok") << Check(report, name).dump(2);
  }
  // Whether this machine's clock is NTP-synchronised is not the test's to decide.
  EXPECT_THAT(Check(report, "clock")["status"].get<std::string>(), AnyOf("ok", "warn"));
  EXPECT_EQ(Check(report, "clock")["metrics"]["steady_backwards"], 0);

  const nlohmann::json& camera = Check(report, "camera")["metrics"];
  EXPECT_NEAR(camera["rate_hz"].get<double>(), 10.0, 1.0);
  EXPECT_EQ(camera["expected_rate_hz"], 10.0);
  EXPECT_GE(camera["frames"].get<int>(), 8);
  EXPECT_EQ(camera["width"], 512);
  EXPECT_EQ(camera["height"], 424);
  EXPECT_GT(camera["valid_depth_fraction"].get<double>(), 0.2);
  EXPECT_EQ(camera["timestamps_not_increasing"], 0);

  const nlohmann::json& drive = Check(report, "drive");
  EXPECT_THAT(drive["detail"].get<std::string>(),
              HasSubstr("neutral commands sent (never motion)"));
  EXPECT_GE(drive["metrics"]["neutral_commands_sent"].get<int>(), 8);
  EXPECT_GT(drive["metrics"]["encoder_reports"].get<int>(), 0);
  EXPECT_EQ(drive["metrics"]["ticks_moved"], 0);

  // The data folder holds no database yet, and the doctor did not create one.
  EXPECT_THAT(Check(report, "storage")["detail"].get<std::string>(), HasSubstr("no database yet"));
  EXPECT_FALSE(fs::exists(root_ / "data" / "autochair.db"));
  EXPECT_TRUE(fs::is_empty(root_ / "data"));
}

TEST_F(DoctorTest, TextOutputHasOneLinePerCheckAndASummary) {
  EXPECT_EQ(Run({"--data-dir", DataDir(), "--seconds", "0.5"}), 0) << out_.str() << err_.str();
  const std::string text = out_.str();
  EXPECT_THAT(text, HasSubstr("neutral commands only"));
  for (const char* line : {"\nok    config   built-in defaults", "\nok    camera   sim-camera",
                           "\nok    drive    sim-drive", "\nok    storage  "}) {
    EXPECT_THAT(text, HasSubstr(line)) << text;
  }
  EXPECT_THAT(text, AnyOf(HasSubstr("\nok    clock    "), HasSubstr("\nwarn  clock    ")));
  EXPECT_THAT(text, HasSubstr("summary: "));
  EXPECT_THAT(text, HasSubstr(" 0 fail"));
}

TEST_F(DoctorTest, ReplayOfAMissingFolderFailsTheCameraWithAHint) {
  const std::string missing = (root_ / "no-such-recording").string();
  const std::string config =
      WriteConfig(R"({"devices": {"camera": "replay", "replay_dir": ")" + missing + R"("}})");
  int code = -1;
  const nlohmann::json report =
      RunJson({"--config", config, "--data-dir", DataDir(), "--seconds", "0.3"}, &code);
  ASSERT_FALSE(report.is_discarded()) << out_.str();
  EXPECT_EQ(code, 1);
  EXPECT_EQ(report["ok"], false);
  const nlohmann::json& camera = Check(report, "camera");
  EXPECT_EQ(camera["status"], "fail");
  EXPECT_EQ(camera["metrics"]["found"], false);
  EXPECT_THAT(camera["hint"].get<std::string>(), HasSubstr("recording folder missing"));
  EXPECT_THAT(camera["hint"].get<std::string>(), HasSubstr(missing));
  // The drive is checked on its own: a missing camera does not hide it.
  EXPECT_EQ(Check(report, "drive")["status"], "ok");
}

// A recording of `count` frames at 10 Hz: a flat wall 2 m away, a quarter of it without return.
void WriteRecording(const fs::path& dir, int width, int height, int count) {
  auto writer = hw::RecordingWriter::Create(dir.string());
  ASSERT_TRUE(writer.ok()) << writer.status().ToString();
  for (int i = 0; i < count; ++i) {
    nav::RgbdFrame frame;
    frame.stamp = nav::TimeFromSeconds(100.0 + 0.1 * i);
    frame.sequence = static_cast<std::uint64_t>(i);
    frame.intrinsics.width = width;
    frame.intrinsics.height = height;
    frame.depth_mm.assign(static_cast<std::size_t>(width) * height, 2000);
    std::fill(frame.depth_mm.begin(), frame.depth_mm.begin() + frame.depth_mm.size() / 4, 0);
    frame.rgb.assign(3 * frame.depth_mm.size(), 128);
    ASSERT_TRUE(writer->Write(frame).ok());
  }
}

TEST_F(DoctorTest, ReplayOfARecordingIsOkAtItsOwnRate) {
  const nav::CameraIntrinsics defaults;
  WriteRecording(root_ / "hall", defaults.width, defaults.height, 15);
  const std::string config = WriteConfig(R"({"devices": {"camera": "replay", "replay_dir": ")" +
                                         (root_ / "hall").string() + R"("}})");
  int code = -1;
  const nlohmann::json report =
      RunJson({"--config", config, "--data-dir", DataDir(), "--seconds", "1"}, &code);
  ASSERT_FALSE(report.is_discarded()) << out_.str();
  const nlohmann::json& camera = Check(report, "camera");
  EXPECT_EQ(camera["status"], "ok") << camera.dump(2);
  EXPECT_NEAR(camera["metrics"]["expected_rate_hz"].get<double>(), 10.0, 1e-6);
  EXPECT_NEAR(camera["metrics"]["rate_hz"].get<double>(), 10.0, 1.0);
  EXPECT_NEAR(camera["metrics"]["valid_depth_fraction"].get<double>(), 0.75, 1e-6);
  EXPECT_EQ(code, 0) << out_.str();
}

TEST_F(DoctorTest, ReplayOfAnotherSizeFailsAgainstTheConfiguredIntrinsics) {
  WriteRecording(root_ / "small", 160, 120, 12);
  const std::string config = WriteConfig(R"({"devices": {"camera": "replay", "replay_dir": ")" +
                                         (root_ / "small").string() + R"("}})");
  int code = -1;
  const nlohmann::json report =
      RunJson({"--config", config, "--data-dir", DataDir(), "--seconds", "0.5"}, &code);
  ASSERT_FALSE(report.is_discarded()) << out_.str();
  EXPECT_EQ(code, 1);
  const nlohmann::json& camera = Check(report, "camera");
  EXPECT_EQ(camera["status"], "fail");
  EXPECT_THAT(camera["detail"].get<std::string>(), HasSubstr("160x120, configured 512x424"));
  EXPECT_THAT(camera["hint"].get<std::string>(), HasSubstr("sim.camera.intrinsics"));
}

TEST_F(DoctorTest, SerialDriveOnAMissingDeviceFailsWithAHint) {
  const std::string device = (root_ / "ttyUSB-not-there").string();
  const std::string config =
      WriteConfig(R"({"devices": {"drive": "serial", "serial": {"device": ")" + device + R"("}}})");
  int code = -1;
  const nlohmann::json report =
      RunJson({"--config", config, "--data-dir", DataDir(), "--seconds", "0.3"}, &code);
  ASSERT_FALSE(report.is_discarded()) << out_.str();
  EXPECT_EQ(code, 1);
  const nlohmann::json& drive = Check(report, "drive");
  EXPECT_EQ(drive["status"], "fail");
  EXPECT_THAT(drive["detail"].get<std::string>(), HasSubstr(device));
  EXPECT_THAT(drive["hint"].get<std::string>(), HasSubstr("dialout"));
  EXPECT_THAT(drive["hint"].get<std::string>(), HasSubstr("/dev/serial/by-id"));
  EXPECT_EQ(Check(report, "camera")["status"], "ok");

  // The text form prints the hint under the failed line.
  EXPECT_EQ(Run({"--config", config, "--data-dir", DataDir(), "--seconds", "0.3"}), 1);
  EXPECT_THAT(out_.str(), HasSubstr("\nfail  drive    "));
  EXPECT_THAT(out_.str(), HasSubstr("\n      hint: check devices.serial.device"));
  EXPECT_THAT(out_.str(), HasSubstr("not ready to drive"));
}

TEST_F(DoctorTest, SerialBoardGetsOnlyNeutralCommands) {
  auto board = hw::serial::fake::FakeBoard::Create();
  if (!board) GTEST_SKIP() << "no pseudo-terminal on this machine";
  board->Start();
  board->SetTicks(1000, -1000);
  const std::string config =
      WriteConfig(R"({"devices": {"drive": "serial", "serial": {"device": ")" +
                  board->device_path() + R"("}}})");
  int code = -1;
  const nlohmann::json report =
      RunJson({"--config", config, "--data-dir", DataDir(), "--seconds", "1"}, &code);
  ASSERT_FALSE(report.is_discarded()) << out_.str();
  const nlohmann::json& drive = Check(report, "drive");
  EXPECT_EQ(drive["status"], "ok") << drive.dump(2);
  EXPECT_EQ(drive["metrics"]["heartbeat_seen"], true);
  EXPECT_EQ(drive["metrics"]["checksum_errors"], 0);
  EXPECT_GT(drive["metrics"]["encoder_reports"].get<int>(), 10);
  EXPECT_EQ(drive["metrics"]["ticks_moved"], 0);
  EXPECT_EQ(code, 0) << out_.str();

  const auto commands = board->commands();
  ASSERT_GE(commands.size(), 8u);
  for (const auto& c : commands) {
    EXPECT_EQ(c.command.forward, 0);
    EXPECT_EQ(c.command.turn, 0);
  }
  EXPECT_EQ(board->output().forward, 0);
  EXPECT_EQ(board->output().turn, 0);
  board->Stop();
}

TEST_F(DoctorTest, SerialBoardFaultFailsTheDrive) {
  auto board = hw::serial::fake::FakeBoard::Create();
  if (!board) GTEST_SKIP() << "no pseudo-terminal on this machine";
  board->Start();
  board->SetFault(2, 17);  // controller_trip
  const std::string config =
      WriteConfig(R"({"devices": {"drive": "serial", "serial": {"device": ")" +
                  board->device_path() + R"("}}})");
  int code = -1;
  const nlohmann::json report =
      RunJson({"--config", config, "--data-dir", DataDir(), "--seconds", "0.5"}, &code);
  ASSERT_FALSE(report.is_discarded()) << out_.str();
  EXPECT_EQ(code, 1);
  const nlohmann::json& drive = Check(report, "drive");
  EXPECT_EQ(drive["status"], "fail");
  EXPECT_THAT(drive["detail"].get<std::string>(), HasSubstr("board_fault"));
  EXPECT_THAT(drive["hint"].get<std::string>(), HasSubstr("power-cycle"));
  board->Stop();
}

TEST_F(DoctorTest, RnetOnAMissingBusFailsWithIpLinkHintAndWarnsAboutEncoders) {
  const std::string config =
      WriteConfig(R"({"devices": {"drive": "rnet", "rnet": {"interface": "can9"}}})");
  int code = -1;
  const nlohmann::json report =
      RunJson({"--config", config, "--data-dir", DataDir(), "--seconds", "0.3"}, &code);
  ASSERT_FALSE(report.is_discarded()) << out_.str();
  EXPECT_EQ(code, 1);
  const nlohmann::json& drive = Check(report, "drive");
  EXPECT_EQ(drive["status"], "fail");
  EXPECT_THAT(drive["detail"].get<std::string>(), HasSubstr("can9"));
  EXPECT_THAT(drive["detail"].get<std::string>(), HasSubstr("no encoders on R-net"));
  EXPECT_THAT(drive["hint"].get<std::string>(),
              HasSubstr("ip link set can9 up type can bitrate 125000"));
  EXPECT_EQ(drive["metrics"]["encoder_reports"], 0);
}

TEST_F(DoctorTest, InvalidConfigFailsWithTheKeyPathAndSkipsTheDevices) {
  const std::string config = WriteConfig(R"({"devices": {"camra": "sim"}})");
  int code = -1;
  const nlohmann::json report = RunJson({"--config", config, "--seconds", "0.3"}, &code);
  ASSERT_FALSE(report.is_discarded()) << out_.str();
  EXPECT_EQ(code, 1);
  const nlohmann::json& c = Check(report, "config");
  EXPECT_EQ(c["status"], "fail");
  EXPECT_THAT(c["detail"].get<std::string>(), HasSubstr("devices.camra"));
  EXPECT_THAT(c["hint"].get<std::string>(), HasSubstr("autochaird --check-config " + config));
  EXPECT_THAT(Check(report, "camera")["detail"].get<std::string>(), HasSubstr("not checked"));
  ASSERT_EQ(report["checks"].size(), 5u);
}

TEST_F(DoctorTest, BadCommandLineExitsTwo) {
  EXPECT_EQ(Run({"--frobnicate"}), 2);
  EXPECT_THAT(err_.str(), HasSubstr("frobnicate"));
  EXPECT_EQ(Run({"--seconds", "0"}), 2);
  EXPECT_EQ(Run({"--seconds", "abc"}), 2);
  EXPECT_EQ(Run({"stray"}), 2);
  EXPECT_EQ(Run({"--help"}), 0);
  EXPECT_THAT(out_.str(), HasSubstr("autochaird doctor [--config F]"));
}

TEST_F(DoctorTest, UnwritableDataFolderFailsTheCommand) {
  // Under a regular file: no one, root included, can create that folder.
  std::ofstream(root_ / "a-file") << "x";
  int code = -1;
  const nlohmann::json report =
      RunJson({"--data-dir", (root_ / "a-file" / "var").string(), "--seconds", "0.2"}, &code);
  ASSERT_FALSE(report.is_discarded()) << out_.str();
  EXPECT_EQ(code, 1);
  EXPECT_EQ(Check(report, "storage")["status"], "fail");
}

// ---------------------------------------------------------------------------------------------
// The storage check alone.

TEST_F(DoctorTest, StorageParentIsAFile) {
  std::ofstream(root_ / "a-file") << "x";
  const DoctorCheck c = CheckStorage((root_ / "a-file" / "var").string());
  EXPECT_EQ(c.status, CheckStatus::kFail) << c.detail;
  EXPECT_THAT(c.detail, HasSubstr("cannot be created"));
  EXPECT_THAT(c.detail, HasSubstr("is not a folder"));
  ASSERT_FALSE(c.hints.empty());
}

TEST_F(DoctorTest, StorageOnAFileSystemNoOneCanWrite) {
  // /proc refuses new files even to root.
  const DoctorCheck c = CheckStorage("/proc/autochair-doctor-test/var");
  EXPECT_EQ(c.status, CheckStatus::kFail) << c.detail;
  EXPECT_THAT(c.detail, HasSubstr("cannot be created"));
}

TEST_F(DoctorTest, StorageReadOnlyFolder) {
  if (::geteuid() == 0) GTEST_SKIP() << "root writes into read-only folders";
  const fs::path dir = root_ / "data";
  fs::permissions(dir, fs::perms::owner_read | fs::perms::owner_exec);
  const DoctorCheck c = CheckStorage(dir.string());
  EXPECT_EQ(c.status, CheckStatus::kFail) << c.detail;
  EXPECT_THAT(c.detail, HasSubstr("not writable"));
  const DoctorCheck below = CheckStorage((dir / "var").string());
  EXPECT_EQ(below.status, CheckStatus::kFail) << below.detail;
  fs::permissions(dir, fs::perms::owner_all);
}

TEST_F(DoctorTest, StorageMissingButCreatableFolderIsAWarningAndStaysMissing) {
  const fs::path dir = root_ / "later" / "var";
  const DoctorCheck c = CheckStorage(dir.string());
  EXPECT_EQ(c.status, CheckStatus::kWarn) << c.detail;
  EXPECT_THAT(c.detail, HasSubstr("does not exist yet"));
  EXPECT_FALSE(fs::exists(root_ / "later"));
}

TEST_F(DoctorTest, StorageHealthyDatabaseIsOk) {
  const fs::path db_path = root_ / "data" / "autochair.db";
  {
    auto db = maps::Database::Open(db_path.string(), maps::BundledMigrations());
    ASSERT_TRUE(db.ok()) << db.status().ToString();
    // Checked while the server would hold it open (WAL), and after it closed.
    const DoctorCheck open = CheckStorage(DataDir());
    EXPECT_EQ(open.status, CheckStatus::kOk) << open.detail;
  }
  const DoctorCheck c = CheckStorage(DataDir());
  EXPECT_EQ(c.status, CheckStatus::kOk) << c.detail;
  EXPECT_THAT(c.detail, HasSubstr("(current)"));
  EXPECT_THAT(c.detail, HasSubstr("integrity ok"));
  EXPECT_THAT(c.detail, HasSubstr("free"));
  EXPECT_EQ(c.metrics["schema_version"], maps::BundledMigrations().back().version);
  EXPECT_EQ(c.metrics["integrity"], "ok");
  EXPECT_GT(c.metrics["free_bytes"].get<double>(), 0.0);
  // Nothing left behind: no probe file.
  for (const auto& entry : fs::directory_iterator(root_ / "data")) {
    EXPECT_THAT(entry.path().filename().string(), Not(HasSubstr("probe")));
  }
}

TEST_F(DoctorTest, StorageOldSchemaIsAWarningAndIsNotMigrated) {
  const fs::path db_path = root_ / "data" / "autochair.db";
  const auto& all = maps::BundledMigrations();
  ASSERT_GE(all.size(), 2u);
  {
    const std::vector<maps::Migration> older(all.begin(), all.end() - 1);
    auto db = maps::Database::Open(db_path.string(), older);
    ASSERT_TRUE(db.ok()) << db.status().ToString();
  }
  const DoctorCheck c = CheckStorage(DataDir());
  EXPECT_EQ(c.status, CheckStatus::kWarn) << c.detail;
  EXPECT_THAT(c.detail, HasSubstr("migrates it to"));
  EXPECT_EQ(c.metrics["schema_version"], all.back().version - 1);
  const DoctorCheck again = CheckStorage(DataDir());
  EXPECT_EQ(again.metrics["schema_version"], all.back().version - 1);
}

TEST_F(DoctorTest, StorageGarbageDatabaseFailsWithoutACrash) {
  std::ofstream(root_ / "data" / "autochair.db", std::ios::binary)
      << std::string(8192, '\x5a') << "this is not a database";
  const DoctorCheck c = CheckStorage(DataDir());
  EXPECT_EQ(c.status, CheckStatus::kFail) << c.detail;
  EXPECT_THAT(c.detail, HasSubstr("autochair.db"));
  ASSERT_FALSE(c.hints.empty());
  EXPECT_THAT(c.hints.back(), HasSubstr("restore"));

  // And through the command: storage fails, the exit status says so, nothing crashes.
  int code = -1;
  const nlohmann::json report = RunJson({"--data-dir", DataDir(), "--seconds", "0.2"}, &code);
  ASSERT_FALSE(report.is_discarded()) << out_.str();
  EXPECT_EQ(code, 1);
  EXPECT_EQ(Check(report, "storage")["status"], "fail");
}

TEST_F(DoctorTest, StorageDamagedPagesFailTheIntegrityCheck) {
  const fs::path db_path = root_ / "data" / "autochair.db";
  {
    auto db = maps::Database::Open(db_path.string(), maps::BundledMigrations());
    ASSERT_TRUE(db.ok()) << db.status().ToString();
    ASSERT_TRUE((*db)->Exec("PRAGMA wal_checkpoint(TRUNCATE)", "checkpoint").ok());
  }
  const auto size = fs::file_size(db_path);
  ASSERT_GT(size, 8192u);
  {
    // Keep the header page, overwrite everything after it.
    std::fstream f(db_path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(4096);
    const std::string junk(size - 4096, '\xa5');
    f.write(junk.data(), static_cast<std::streamsize>(junk.size()));
  }
  const DoctorCheck c = CheckStorage(DataDir());
  EXPECT_EQ(c.status, CheckStatus::kFail) << c.detail;
  ASSERT_FALSE(c.hints.empty());
  EXPECT_THAT(c.hints.back(), HasSubstr("restore"));
}

}  // namespace
}  // namespace autochair::server
