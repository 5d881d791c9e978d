// The real autochaird when its data folder stops taking writes while it runs: the disk fills
// up (a small tmpfs filled to the last byte, or the file size limit lowered to 0 with
// prlimit), or the folder goes read-only (writes fail with EROFS, through an LD_PRELOAD shim:
// a running server keeps its files open, so chmod changes nothing for it, and a read-only
// remount is refused with EBUSY while files are open for writing).
// Each time: every save answers an error that says what and where, the versions stored before
// are intact, the server keeps running and the chair keeps driving on the map it has in
// memory, and once the fault is gone saves work again without a restart.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "hw/sim/world_loader.h"
#include "hw/sim/world_map.h"
#include "maps/map_store.h"
#include "tests/server/durability/durability_support.h"

namespace autochair::durability {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ::testing::HasSubstr;

const Eigen::Vector2d kKitchen(9.5, 3.0);  // free floor in the test world, 8 m from the start

struct StoredVersion {
  json info;  // as the API gave it
  std::vector<std::int8_t> cells;
};

class StorageFaultTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(ServerBinary())) GTEST_SKIP() << "no " << ServerBinary();
    work_ = fs::path(::testing::TempDir()) /
            ("durability_" +
             std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(work_);
    fs::create_directories(work_);
    data_ = work_ / "data";
    world_ = std::string(AUTOCHAIR_SOURCE_DIR) + "/tests/e2e/e2e_world.json";
    options_.config_path = WriteTestConfig((work_ / "config.json").string());
    options_.world = world_;
    options_.log_path = (work_ / "autochaird.log").string();
  }
  void TearDown() override {
    server_.Stop(SIGKILL);
    if (!mount_.empty()) ::umount2(mount_.c_str(), MNT_DETACH);
    if (!HasFailure()) fs::remove_all(work_);
  }

  // The data folder on a 4 MiB tmpfs of this test's own mount namespace (nothing leaks out of
  // the test process). False when this machine does not let us mount.
  bool MountTmpfs(std::string* why) {
    if (::unshare(CLONE_NEWNS) != 0) {
      *why = std::string("unshare(CLONE_NEWNS): ") + std::strerror(errno);
      return false;
    }
    if (::mount("none", "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0) {
      *why = std::string("making / private: ") + std::strerror(errno);
      return false;
    }
    const fs::path point = work_ / "small-disk";
    fs::create_directories(point);
    if (::mount("tmpfs", point.c_str(), "tmpfs", 0, "size=4m,mode=0755") != 0) {
      *why = std::string("mount tmpfs: ") + std::strerror(errno);
      return false;
    }
    mount_ = point.string();
    data_ = point / "data";
    return true;
  }

  void Start() {
    fs::create_directories(data_);
    data_ = fs::canonical(data_);
    options_.data_dir = data_.string();
    if (token_.empty()) {
      auto token = CreateOperatorToken(data_.string());
      ASSERT_TRUE(token.ok()) << token.status().ToString();
      token_ = *token;
    }
    auto started = server_.Start(options_);
    ASSERT_TRUE(started.ok()) << started.ToString();
  }

  HttpResponse Call(const std::string& method, const std::string& target,
                    const json& body = nullptr) {
    return Http(server_.port(), method, target, token_, body.is_null() ? "" : body.dump());
  }

  // The world's own map imported, approved and activated (so the chair navigates on a stored
  // version), and an edit of it: two versions to keep intact.
  void StoreTheActiveMap() {
    auto world = hw::sim::LoadWorldFile(world_);
    ASSERT_TRUE(world.ok()) << world.status().ToString();
    const nav::Grid grid = hw::sim::WorldOccupancyGrid(*world, nav::ChairModel{});
    HttpResponse r = Call("POST", "/api/v1/maps/import", ImportBody("flat", grid, "world"));
    ASSERT_EQ(r.status, 202) << r.body;
    r = WaitForJob(server_.port(), token_, r.Json().at("job").get<std::int64_t>());
    ASSERT_EQ(r.Json().value("state", ""), "done") << r.body;
    const json v1 = r.Json().at("result");
    map_ = v1.at("map").get<std::int64_t>();
    const std::string base = "/api/v1/maps/" + std::to_string(map_) + "/versions/";
    r = Call("POST", base + std::to_string(v1.at("id").get<std::int64_t>()) + "/approve");
    ASSERT_EQ(r.status, 200) << r.body;
    stored_.push_back({r.Json(), grid.cells()});
    r = Call("POST", base + std::to_string(v1.at("id").get<std::int64_t>()) + "/activate");
    ASSERT_EQ(r.status, 200) << r.body;
    // The edit marks a cell in a corner, away from the chair's way.
    r = Call("POST", "/api/v1/maps/" + std::to_string(map_) + "/versions",
             {{"parent", v1.at("id")},
              {"note", "corner"},
              {"edits", json::array({{{"shape", "cells"},
                                      {"value", "occupied"},
                                      {"cells", json::array({json::array({0, 0})})}}})}});
    ASSERT_EQ(r.status, 201) << r.body;
    nav::Grid edited = grid;
    edited.at({0, 0}) = nav::kCellOccupied;
    stored_.push_back({r.Json(), edited.cells()});
    geometry_ = grid;
  }

  void WaitReady() {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    HttpResponse r;
    while (std::chrono::steady_clock::now() < deadline) {
      r = Http(server_.port(), "GET", "/readyz", "");
      if (r.status == 200) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    FAIL() << "/readyz never passed: " << r.status << " " << r.body;
  }

  // An error answer that names the fault and the data folder.
  void ExpectFaultError(const std::string& what, int status, const json& error) {
    SCOPED_TRACE(what);
    EXPECT_GE(status, 400);
    ASSERT_TRUE(error.is_object()) << error.dump();
    EXPECT_EQ(error.value("code", ""), code_) << error.dump();
    const std::string message = error.value("message", "");
    EXPECT_THAT(message, HasSubstr(phrase_));
    EXPECT_THAT(message, HasSubstr(data_.string()));
  }
  void ExpectFaultError(const std::string& what, const HttpResponse& r) {
    const json body = r.Json();
    ExpectFaultError(what, r.status, body.is_object() ? body.value("error", json()) : json());
  }

  // Every kind of map save fails with a clear error while the fault lasts.
  void ExpectSavesFail() {
    const std::string map = "/api/v1/maps/" + std::to_string(map_);
    const json parent = stored_.back().info.at("id");
    ExpectFaultError("edit", Call("POST", map + "/versions",
                                  {{"parent", parent},
                                   {"edits", json::array({{{"shape", "rectangle"},
                                                           {"value", "occupied"},
                                                           {"min", {0.0, 0.0}},
                                                           {"max", {0.3, 0.3}}}})}}));
    ExpectFaultError(
        "editor save",
        Call("POST", map + "/changes",
             {{"destinations", json::array({{{"name", "Kitchen"},
                                             {"pose", {{"x", 9.5}, {"y", 3.0}, {"yaw", 0}}}}})}}));
    ExpectFaultError("approve", Call("POST", map + "/versions/" + parent.dump() + "/approve"));
    ExpectFaultError("create map", Call("POST", "/api/v1/maps", {{"name", "office"}}));
    nav::Grid small(Eigen::Vector2d::Zero(), 0.05, 30, 20, nav::kCellFree);
    HttpResponse r = Call("POST", "/api/v1/maps/import", ImportBody("office", small, ""));
    ASSERT_EQ(r.status, 202) << r.body;
    r = WaitForJob(server_.port(), token_, r.Json().at("job").get<std::int64_t>());
    ASSERT_EQ(r.Json().value("state", ""), "failed") << r.body;
    ExpectFaultError("import job", 400, r.Json().at("error"));
  }

  // The stored versions, as the API shows and exports them.
  void ExpectVersionsIntact() {
    HttpResponse r = Call("GET", "/api/v1/maps/" + std::to_string(map_) + "/versions");
    ASSERT_EQ(r.status, 200) << r.body;
    const json list = r.Json();
    ASSERT_EQ(list.size(), stored_.size()) << list.dump();
    for (std::size_t i = 0; i < stored_.size(); ++i) {
      EXPECT_EQ(list[i], stored_[i].info) << i;
      r = Call("GET", "/api/v1/maps/" + std::to_string(map_) + "/versions/" +
                          list[i].at("id").dump() + "/export/map.pgm?mode=raw");
      ASSERT_EQ(r.status, 200) << r.body;
      auto cells = CellsFromRawPgm(r.body, geometry_);
      ASSERT_TRUE(cells.ok()) << cells.status().ToString();
      EXPECT_EQ(Checksum(*cells), Checksum(stored_[i].cells)) << "content of version " << i;
    }
    r = Call("GET", "/api/v1/maps");
    ASSERT_EQ(r.status, 200);
    EXPECT_EQ(r.Json().size(), 1u) << "a failed save left a map: " << r.body;
  }

  // Alive, ready, and driving to the kitchen on the map in memory.
  void ExpectStillNavigating() {
    EXPECT_EQ(Http(server_.port(), "GET", "/livez", "").status, 200);
    const HttpResponse ready = Http(server_.port(), "GET", "/readyz", "");
    EXPECT_EQ(ready.status, 200) << ready.body;
    HttpResponse status = Call("GET", "/api/v1/status");
    ASSERT_EQ(status.status, 200);
    const double start_x = status.Json().at("pose").at("x").get<double>();
    const HttpResponse goal =
        Call("POST", "/api/v1/goals",
             {{"pose", {{"x", kKitchen.x()}, {"y", kKitchen.y()}, {"yaw", 0.0}}}});
    // The goal log is a write too: when it fails the chair still gets the goal, and the
    // answer says the record is missing and why.
    ASSERT_EQ(goal.status, 201) << goal.body;
    const json accepted = goal.Json();
    if (accepted.contains("recorded")) {
      EXPECT_EQ(accepted.at("recorded"), false) << goal.body;
      EXPECT_THAT(accepted.value("warning", ""), HasSubstr(phrase_)) << goal.body;
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    double x = start_x;
    while (std::chrono::steady_clock::now() < deadline && x < start_x + 0.5) {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      status = Call("GET", "/api/v1/status");
      ASSERT_EQ(status.status, 200);
      x = status.Json().at("pose").at("x").get<double>();
    }
    EXPECT_GE(x, start_x + 0.5) << "the chair did not drive off on the map in memory: "
                                << status.body;
    EXPECT_EQ(Call("POST", "/api/v1/goals/cancel").status / 100, 2);
  }

  void ExpectSavesWorkAgain() {
    const HttpResponse r =
        Call("POST", "/api/v1/maps/" + std::to_string(map_) + "/versions",
             {{"parent", stored_.back().info.at("id")},
              {"note", "after"},
              {"edits", json::array({{{"shape", "cells"},
                                      {"value", "free"},
                                      {"cells", json::array({json::array({0, 0})})}}})}});
    EXPECT_EQ(r.status, 201) << r.body;
  }

  // After the server stopped: the database is whole and holds the stored versions.
  void ExpectDatabaseIntact() {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open_v2((data_ / "autochair.db").c_str(), &db, SQLITE_OPEN_READONLY, nullptr),
              SQLITE_OK);
    sqlite3_stmt* stmt = nullptr;
    sqlite3_prepare_v2(db, "PRAGMA integrity_check", -1, &stmt, nullptr);
    ASSERT_EQ(sqlite3_step(stmt), SQLITE_ROW);
    EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0)), "ok");
    sqlite3_finalize(stmt);
    sqlite3_prepare_v2(db, "SELECT count(*) FROM map_versions", -1, &stmt, nullptr);
    ASSERT_EQ(sqlite3_step(stmt), SQLITE_ROW);
    EXPECT_EQ(sqlite3_column_int64(stmt, 0), static_cast<std::int64_t>(stored_.size()) + 1);
    sqlite3_finalize(stmt);
    sqlite3_close_v2(db);
  }

  // The whole scenario around one fault.
  template <typename Engage, typename Clear>
  void Run(Engage engage, Clear clear) {
    ASSERT_NO_FATAL_FAILURE(Start());
    ASSERT_NO_FATAL_FAILURE(StoreTheActiveMap());
    ASSERT_NO_FATAL_FAILURE(WaitReady());
    ASSERT_NO_FATAL_FAILURE(engage());
    ExpectSavesFail();
    ExpectVersionsIntact();
    ExpectStillNavigating();
    ASSERT_NO_FATAL_FAILURE(clear());
    ExpectSavesWorkAgain();
    const int status = server_.Stop(SIGTERM);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "wait status " << status;
    ExpectDatabaseIntact();
  }

  fs::path work_, data_;
  std::string world_, mount_, token_;
  ServerProcess::Options options_;
  ServerProcess server_;
  std::int64_t map_ = 0;
  std::vector<StoredVersion> stored_;
  nav::Grid geometry_;
  std::string code_, phrase_;  // the error every save must give
};

TEST_F(StorageFaultTest, DiskFullOnASmallTmpfs) {
  std::string why;
  if (!MountTmpfs(&why)) GTEST_SKIP() << "cannot mount a tmpfs here (" << why << ")";
  code_ = "storage_full";
  phrase_ = "disk full";
  const fs::path filler = fs::path(mount_) / "filler";
  Run(
      [&] {
        // Fill the disk to the last byte.
        std::FILE* f = std::fopen(filler.c_str(), "wb");
        ASSERT_NE(f, nullptr);
        std::vector<char> block(4096, 'x');
        std::setvbuf(f, nullptr, _IONBF, 0);
        while (std::fwrite(block.data(), 1, block.size(), f) == block.size()) {
        }
        while (std::fwrite(block.data(), 1, 1, f) == 1) {
        }
        std::fclose(f);
      },
      [&] { fs::remove(filler); });
}

TEST_F(StorageFaultTest, DiskFullByTheFileSizeLimit) {
  // RLIMIT_FSIZE 0: every write to a file fails with EFBIG, as on a full disk. SIGXFSZ is
  // ignored in the server, as it is not by default.
  code_ = "storage_full";
  phrase_ = "disk full";
  options_.ignore_sigxfsz = true;
  rlimit saved{};
  Run(
      [&] {
        ASSERT_EQ(::prlimit(server_.pid(), RLIMIT_FSIZE, nullptr, &saved), 0);
        const rlimit none{0, saved.rlim_max};
        ASSERT_EQ(::prlimit(server_.pid(), RLIMIT_FSIZE, &none, nullptr), 0)
            << std::strerror(errno);
      },
      [&] { ASSERT_EQ(::prlimit(server_.pid(), RLIMIT_FSIZE, &saved, nullptr), 0); });
}

TEST_F(StorageFaultTest, ReadOnlyDataFolder) {
  code_ = "storage_read_only";
  phrase_ = "data folder is read-only";
  const fs::path flag = work_ / "read-only";
  fs::create_directories(data_);
  options_.env = {std::string("LD_PRELOAD=") + AUTOCHAIR_FAULT_SHIM,
                  "AUTOCHAIR_FAULT_DIR=" + fs::canonical(data_).string(),
                  "AUTOCHAIR_FAULT_FILE=" + flag.string()};
  Run([&] { std::ofstream(flag) << "R"; }, [&] { fs::remove(flag); });
}

}  // namespace
}  // namespace autochair::durability
