// Fault injection (issue 11): the whole stack in lockstep simulation with devices that fail the
// way real ones do, a fixed seed per trial and the outcome asserted in every trial; and the
// real-time runner with the real API on loopback while WebSocket clients misbehave.
#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <thread>

#include "maps/accounts.h"
#include "maps/database.h"
#include "maps/map_store.h"
#include "nav/costmap/footprint.h"
#include "nav/executive/safety_gate.h"
#include "server/api/api_server.h"
#include "server/http/http_listener.h"
#include "server/runtime/realtime_runner.h"
#include "tests/server/runtime/fault_devices.h"
#include "tests/server/runtime/nav_scenario.h"

namespace autochair::server::testing {
namespace {

using nav::executive::MissionState;
using Fault = FaultyCamera::Fault;
using DriveFaultKind = FaultyDrive::Fault;

constexpr double kTick = 0.1;  // the control period, s

std::string RoomWorld() {
  return WriteWorld("room", R"({"format": "autochair-world/1", "name": "room",
    "walls": [{"from": [0, 0], "to": [10, 0]}, {"from": [10, 0], "to": [10, 10]},
              {"from": [10, 10], "to": [0, 10]}, {"from": [0, 10], "to": [0, 0]}],
    "starts": [{"name": "middle", "pose": [1.5, 5, 0]}]})");
}

// The real API over a scenario's runtime, on a fresh database: /readyz and /api/v1/status as
// the UI and the monitoring get them (Handle, no socket).
class ApiProbe {
 public:
  explicit ApiProbe(Runtime& runtime, const std::string& tag) {
    dir_ = std::filesystem::path(::testing::TempDir()) / ("fault_injection_api_" + tag);
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    auto db = maps::Database::Open((dir_ / "autochair.db").string(), maps::BundledMigrations());
    EXPECT_TRUE(db.ok()) << db.status().ToString();
    db_ = std::move(db).value();
    store_ = std::make_unique<maps::MapStore>(*db_);
    accounts_ = std::make_unique<maps::AccountStore>(*db_);
    token_ = *accounts_->CreateToken("vic", maps::Role::kViewer, "test");
    options_.rate_limit_burst = 100000;
    options_.metrics_public = true;
    api_ = std::make_unique<api::ApiServer>(ioc_, options_, runtime, *store_, *accounts_, 1 << 20);
  }
  ~ApiProbe() {
    api_.reset();
    db_.reset();
    std::filesystem::remove_all(dir_);
  }
  api::ApiServer& api() { return *api_; }
  const std::string& token() const { return token_; }
  Response Get(const std::string& target) {
    Request req{http::verb::get, target, 11};
    req.set(http::field::authorization, "Bearer " + token_);
    req.prepare_payload();
    return api_->Handle(req, ClientInfo{"127.0.0.1"});
  }
  nlohmann::json Json(const std::string& target) {
    return nlohmann::json::parse(Get(target).body(), nullptr, false);
  }

 private:
  std::filesystem::path dir_;
  std::unique_ptr<maps::Database> db_;
  std::unique_ptr<maps::MapStore> store_;
  std::unique_ptr<maps::AccountStore> accounts_;
  std::string token_;
  boost::asio::io_context ioc_;
  api::ApiOptions options_;
  std::unique_ptr<api::ApiServer> api_;
};

bool Zero(const RuntimeState& s) {
  return (!s.cmd_vel || s.cmd_vel->value.IsZero()) && s.joystick == hw::JoystickCommand{};
}

// ---------------------------------------------------------------------------------------------
// 1. Camera frames stop, freeze (same stamp; same image, new stamps) or arrive late.

const char* Name(Fault f) {
  switch (f) {
    case Fault::kStopped:
      return "stopped";
    case Fault::kFrozenStamp:
      return "frozen (same stamp)";
    case Fault::kFrozenNewStamp:
      return "frozen (same image, new stamps)";
    case Fault::kLate:
      return "late by 0.5 s";
    default:
      return "none";
  }
}

TEST(FaultInjectionTest, StaleCameraDataStopsTheChairWithin200MsAndOnlyFreshDataResumes) {
  const double limit = nav::executive::SafetyGateOptions{}.max_camera_age_s;
  const std::string world = RoomWorld();
  const Fault faults[] = {Fault::kStopped, Fault::kFrozenStamp, Fault::kFrozenNewStamp,
                          Fault::kLate};
  constexpr int kSeeds = 4;  // trials per fault, each with its own seed and fault onset
  for (const Fault fault : faults) {
    for (int seed = 1; seed <= kSeeds; ++seed) {
      SCOPED_TRACE(std::string(Name(fault)) + ", seed " + std::to_string(seed));
      Config config;
      config.sim.seed = seed;
      NavScenario run(world, config);
      ASSERT_TRUE(run.ok());
      auto camera = std::make_unique<FaultyCamera>(std::move(run.devices().camera));
      FaultyCamera& cam = *camera;
      run.devices().camera = std::move(camera);
      ApiProbe probe(run.runtime(), "camera");
      run.RunFor(0.5);
      run.GoTo(nav::Pose2(9.0, 5.0, 0.0));
      run.RunFor(1.5 + 0.13 * seed);  // driving by now; the onset moves against the frames
      ASSERT_GT(run.state().cmd_vel->value.linear, 0.1);
      ASSERT_GT(run.sim().true_speed(), 0.1);

      cam.SetFault(fault);
      const nav::Time onset = run.now();
      auto fresh = [&](const RuntimeState& s) {
        return s.perception && nav::ToSeconds(s.now - s.perception->stamp) <= limit;
      };
      std::optional<nav::Time> stale_at, stopped_at;
      while (nav::ToSeconds(run.now() - onset) < 2.5) {
        run.RunFor(kTick);
        const RuntimeState& s = run.state();
        if (!fresh(s) && !stale_at) stale_at = s.now;
        if (stale_at && !stopped_at && Zero(s)) stopped_at = s.now;
        // Once stale, nothing but zero goes to the chair while the fault lasts.
        if (stale_at) {
          EXPECT_TRUE(Zero(s)) << "at +" << nav::ToSeconds(s.now - onset) << " s";
        }
      }
      ASSERT_TRUE(stale_at) << "the data never went stale";
      ASSERT_TRUE(stopped_at);
      EXPECT_LE(nav::ToSeconds(*stopped_at - *stale_at), 0.2);
      // Stale no later than the limit after the last good frame (plus a frame period).
      EXPECT_LE(nav::ToSeconds(*stale_at - onset), limit + 0.2);
      EXPECT_EQ(run.state().nav.gate_reason, "stale_camera");
      EXPECT_EQ(probe.Json("/api/v1/status")["gate"]["code"], "stale_camera");
      // Readiness says so too: late frames warn, frames gone for good fail.
      EXPECT_NE(probe.Json("/readyz")["checks"]["camera"][0]["status"], "pass");
      EXPECT_EQ(run.sim().true_speed(), 0.0);  // physically stopped, not just commanded
      if (fault == Fault::kFrozenStamp || fault == Fault::kFrozenNewStamp) {
        EXPECT_NE(run.state().camera_status.detail.find("frozen"), std::string::npos)
            << run.state().camera_status.detail;
      }

      // Fresh data again: the chair drives on, but not a tick before it is fresh.
      cam.SetFault(Fault::kNone);
      ASSERT_TRUE(run.RunUntil(
          [&](const RuntimeState& s) {
            if (!fresh(s)) EXPECT_TRUE(Zero(s));
            return fresh(s);
          },
          1.0));
      EXPECT_TRUE(run.RunUntil([](const RuntimeState& s) { return s.sim->speed > 0.1; }, 3.0))
          << "the chair did not drive on";
      EXPECT_TRUE(run.state().camera_status.detail.find("frozen") == std::string::npos);
      EXPECT_EQ(run.contacts(), 0) << run.last_contact();
    }
  }
}

// ---------------------------------------------------------------------------------------------
// 2. Encoders freeze or jump; the drive board goes silent or reports a fault.

struct DriveCase {
  DriveFaultKind fault;
  hw::DriveFault expected;
  double within_s;  // the fault must be raised this soon after the onset
  const char* name;
};

bool Has(const hw::DriveStatus& s, hw::DriveFault f) {
  return std::find(s.faults.begin(), s.faults.end(), f) != s.faults.end();
}

TEST(FaultInjectionTest, DriveAndEncoderFaultsStopTheChairAndShowInReadyzAndStatus) {
  const std::string world = RoomWorld();
  const DriveCase cases[] = {
      // Frozen: 1 s of being driven without a count (hw/driver/encoder_monitor.h), plus a tick.
      {DriveFaultKind::kEncodersFrozen, hw::DriveFault::kEncoderFrozen, 1.2, "encoders frozen"},
      {DriveFaultKind::kEncoderJump, hw::DriveFault::kEncoderJump, 0.1, "encoder jump"},
      // Silent: the serial drive's 300 ms board timeout, plus a tick.
      {DriveFaultKind::kBoardSilent, hw::DriveFault::kBoardSilent, 0.4, "board silent"},
      {DriveFaultKind::kBoardFault, hw::DriveFault::kBoardFault, 0.1, "board fault"},
  };
  constexpr int kSeeds = 3;
  for (const DriveCase& c : cases) {
    for (int seed = 1; seed <= kSeeds; ++seed) {
      SCOPED_TRACE(std::string(c.name) + ", seed " + std::to_string(seed));
      Config config;
      config.sim.seed = 10 + seed;
      NavScenario run(world, config);
      ASSERT_TRUE(run.ok());
      auto drive = std::make_unique<FaultyDrive>(std::move(run.devices().drive));
      FaultyDrive& faulty = *drive;
      run.devices().drive = std::move(drive);
      ApiProbe probe(run.runtime(), "drive");
      run.RunFor(0.5);
      run.GoTo(nav::Pose2(9.0, 5.0, 0.0));
      run.RunFor(1.5 + 0.17 * seed);
      ASSERT_GT(run.sim().true_speed(), 0.1);
      ASSERT_EQ(probe.Json("/readyz")["checks"]["drive"][0]["status"], "pass");

      faulty.SetFault(c.fault, run.now());
      const nav::Time onset = run.now();
      std::optional<nav::Time> fault_at;
      // Watched until the chair has had time to brake (latency 0.4 s, then 0.8 m/s^2 from at
      // most 1 m/s), and less than the 2 s a jump's fault is held (the chair may drive on then).
      while (nav::ToSeconds(run.now() - onset) < c.within_s + 1.6) {
        run.RunFor(kTick);
        const RuntimeState& s = run.state();
        if (!fault_at && Has(s.drive_status, c.expected)) fault_at = s.now;
        if (fault_at) {
          EXPECT_TRUE(Has(s.drive_status, c.expected));
          EXPECT_EQ(s.joystick, hw::JoystickCommand{})
              << "at +" << nav::ToSeconds(s.now - onset) << " s";
        }
      }
      ASSERT_TRUE(fault_at) << "no fault raised";
      EXPECT_LE(nav::ToSeconds(*fault_at - onset), c.within_s + 1e-6);
      EXPECT_LT(run.sim().true_speed(), 0.05);

      const nlohmann::json ready = probe.Json("/readyz");
      EXPECT_EQ(ready["status"], "fail") << ready.dump();
      EXPECT_EQ(ready["checks"]["drive"][0]["status"], "fail") << ready.dump();
      const std::string detail = run.state().drive_status.detail;
      EXPECT_FALSE(detail.empty());
      EXPECT_NE(ready["checks"]["drive"][0].value("output", "").find(detail), std::string::npos)
          << ready.dump();
      EXPECT_EQ(probe.Get("/readyz").result_int(), 503);
      const nlohmann::json status = probe.Json("/api/v1/status");
      bool listed = false;
      for (const auto& f : status["faults"]) {
        listed |= f["code"] == "drive_fault" && f["message"] == detail;
      }
      EXPECT_TRUE(listed) << status["faults"].dump();
      EXPECT_EQ(run.contacts(), 0) << run.last_contact();
    }
  }
}

// ---------------------------------------------------------------------------------------------
// 3. The drive's latency swings between 100 and 400 ms mid-run and the casters fight.

// The bundled office without its two walking people: this test is about the drive's dynamics.
// (With them, runs through the office touch a person even without any fault injected: a
// finding for the tracker and controller, reported with issue 11.)
std::string OfficeWithoutPeople() {
  std::ifstream in(std::string(AUTOCHAIR_SOURCE_DIR) + "/hw/sim/worlds/office.json");
  nlohmann::json office = nlohmann::json::parse(in, nullptr, false);
  EXPECT_FALSE(office.is_discarded());
  office.erase("people");
  return WriteWorld("office", office.dump());
}

TEST(FaultInjectionTest, LatencySwingsAndFightingCastersStillMakeNoContactInTheOffice) {
  constexpr int kTrials = 2;
  for (int trial = 0; trial < kTrials; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    Config config;
    config.sim.seed = 21 + trial;
    // Casters that swing twice as far and for longer than the factory model's 8 deg / 0.3 m.
    const bool baseline = std::getenv("AUTOCHAIR_FAULTS_OFF") != nullptr;  // for comparison
    if (!baseline) {
      config.sim.controller.caster_swing_max_deg = 16.0;
      config.sim.controller.caster_swing_distance = 0.5;
    }
    NavScenario run(OfficeWithoutPeople(), config);
    ASSERT_TRUE(run.ok());
    run.RunFor(0.5);
    run.GoTo(trial == 0 ? "meeting room" : "office 3");
    const std::int64_t events = run.state().nav.events_total;
    // The latency flips between its extremes every 1.5 s (the first flip 0.7 s in).
    std::mt19937 rng(trial + 1);
    double next_flip = 0.7;
    bool slow = false;
    double t = 0;
    bool ended = false;
    while (t < 150.0 && !ended) {
      run.RunFor(kTick);
      t += kTick;
      if (t >= next_flip && !baseline) {
        slow = !slow;
        run.mutable_sim().SetControllerLatency(slow ? 0.4 : 0.1);
        next_flip += 1.0 + std::uniform_real_distribution<double>(0.0, 1.0)(rng);
      }
      ended = run.state().nav.events_total > events &&
              !nav::executive::IsActive(run.state().nav.mission);
    }
    EXPECT_EQ(run.contacts(), 0) << run.last_contact();
    // The claim is about contacts; whether the mission arrived is reported.
    std::cerr << "office trial " << trial << ": "
              << nav::executive::ToString(run.state().nav.mission) << " "
              << run.state().nav.failure.ToString() << "\n";
  }
}

// ---------------------------------------------------------------------------------------------
// 4. A person steps out from behind a door frame 1.0-2.0 m ahead at walking pace.

// A corridor 2.2 m wide, a room north of it through a 0.9 m doorway at x 5.55..6.45, and the
// person in that room beside the doorway, out of the camera's sight behind the wall.
std::string DoorwayWorld(double speed) {
  return WriteWorld("doorway", R"({"format": "autochair-world/1", "name": "doorway",
    "walls": [{"from": [0, 0], "to": [10, 0]}, {"from": [10, 0], "to": [10, 2.2]},
              {"from": [0, 2.2], "to": [0, 0]},
              {"from": [0, 2.2], "to": [5.55, 2.2]}, {"from": [6.45, 2.2], "to": [10, 2.2]},
              {"from": [3.5, 2.2], "to": [3.5, 5]}, {"from": [3.5, 5], "to": [8.5, 5]},
              {"from": [8.5, 5], "to": [8.5, 2.2]}],
    "people": [{"name": "walker", "radius": 0.25, "path": [[5.15, 2.75], [6.2, 0.4]],
                "speed": )" + std::to_string(speed) +
                                   R"(, "start_s": 100000, "wait_s": 100000}],
    "starts": [{"name": "west", "pose": [1.8, 1.1, 0]}]})");
}

TEST(FaultInjectionTest, APersonSteppingOutFromBehindADoorFrameIsNeverTouched) {
  constexpr int kTrials = 100;
  const double front = nav::costmap::Footprint::FromChair(nav::ChairModel{}).front;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ahead(1.0, 2.0), pace(1.0, 1.6);
  int stopped_or_passed = 0;
  double min_ahead = 1e9, max_ahead = -1e9;
  for (int trial = 0; trial < kTrials; ++trial) {
    const double d = ahead(rng), speed = pace(rng);
    SCOPED_TRACE("trial " + std::to_string(trial) + ": " + std::to_string(d) + " m ahead at " +
                 std::to_string(speed) + " m/s");
    Config config;
    config.sim.seed = 100 + trial;
    NavScenario run(DoorwayWorld(speed), config);
    ASSERT_TRUE(run.ok());
    run.GoTo(nav::Pose2(9.3, 1.1, 0.0));
    // The person walks from behind the frame (5.15, 2.75) to the far wall (6.2, 0.4) and stays.
    const Eigen::Vector2d from(5.15, 2.75), to(6.2, 0.4);
    const double length = (to - from).norm();
    // Where the path leaves the frame's shadow: it crosses the wall line y = 2.2.
    const double to_doorway = length * (from.y() - 2.2) / (from.y() - to.y());
    const double door_x = from.x() + (to.x() - from.x()) * (from.y() - 2.2) / (from.y() - to.y());
    bool released = false;
    double released_at = 0, emerged_ahead = -1, speed_at_release = 0, speed_before_contact = 0;
    // A short run: it ends once the person has stood still for 1 s or the chair is past them.
    run.RunUntil(
        [&](const RuntimeState& s) {
          const double x_front = s.sim->world_T_base.x() + front;
          const double elapsed = run.sim().elapsed_s();
          if (s.sim->contacts == 0) speed_before_contact = s.sim->speed;
          if (!released) {
            // Released so that the chair's front is d short of the doorway when the person
            // reaches it, at the chair's present speed.
            const double walk_s = to_doorway / speed;
            if (door_x - x_front - s.sim->speed * walk_s <= d) {
              run.mutable_sim().SetPersonStart(0, elapsed);
              released = true;
              released_at = elapsed;
              speed_at_release = s.sim->speed;
            }
            return false;
          }
          if (emerged_ahead < 0 && elapsed >= released_at + to_doorway / speed) {
            emerged_ahead = door_x - x_front;
          }
          const bool person_still = elapsed > released_at + length / speed + 1.0;
          const bool passed = s.sim->world_T_base.x() - 0.5 > to.x() + 0.25;
          return person_still || passed || !nav::executive::IsActive(s.nav.mission);
        },
        14.0);
    EXPECT_TRUE(released);
    EXPECT_EQ(run.contacts(), 0) << run.last_contact() << ": the chair drove " << speed_at_release
                                 << " m/s at the release, the person "
                                 << "emerged " << emerged_ahead << " m ahead of its front, "
                                 << speed_before_contact << " m/s before the contact";
    if (emerged_ahead > 0) {
      min_ahead = std::min(min_ahead, emerged_ahead);
      max_ahead = std::max(max_ahead, emerged_ahead);
    }
    stopped_or_passed += run.sim().true_pose().x() > to.x();
  }
  std::cerr << "the chair got past the person in " << stopped_or_passed << " of " << kTrials
            << " trials; the person emerged " << min_ahead << " to " << max_ahead
            << " m ahead of the chair's front\n";
}

// ---------------------------------------------------------------------------------------------
// 5. WebSocket clients stall, then 50 vanish at once: the control loop keeps its 10 Hz.

TEST(FaultInjectionTest, FiftyStallingWebSocketClientsThatVanishCostTheControlLoopNoTick) {
  namespace beast = boost::beast;
  namespace websocket = beast::websocket;
  using tcp = boost::asio::ip::tcp;
  Config config;
  config.sim.camera.render_rgb = false;
  nav::WallClock clock;
  Runtime runtime(config.runtime, clock);
  auto devices = BuildStack(config, runtime, clock.Now());
  ASSERT_TRUE(devices.ok()) << devices.status().ToString();
  UseAsyncSimCamera(**devices, config.sim);
  ApiProbe probe(runtime, "ws");
  api::ApiServer& api = probe.api();
  boost::asio::io_context ioc;  // the listener's I/O threads
  HttpServerOptions http;
  http.bind_address = "127.0.0.1";
  http.port = 0;
  auto listener = HttpListener::Open(ioc, http, api);
  ASSERT_TRUE(listener.ok()) << listener.status().ToString();
  (*listener)->Start();
  std::vector<std::thread> io_threads;
  for (int i = 0; i < 2; ++i) io_threads.emplace_back([&] { ioc.run(); });

  runtime.set_sample_listener([&](std::shared_ptr<const Snapshot> sample, double ms) {
    api.OnSample(std::move(sample), ms);
  });
  RealtimeRunner runner(runtime);
  runner.set_after_tick([&] { api.OnTick(runtime.snapshot()); });
  runner.Start();
  const auto started = std::chrono::steady_clock::now();

  // 50 clients subscribe to everything unthrottled, then never read again.
  constexpr int kClients = 50;
  boost::asio::io_context client_io;
  std::vector<std::unique_ptr<websocket::stream<beast::tcp_stream>>> clients;
  for (int i = 0; i < kClients; ++i) {
    auto ws = std::make_unique<websocket::stream<beast::tcp_stream>>(client_io);
    beast::error_code ec;
    ws->next_layer().connect(
        tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"), (*listener)->port()), ec);
    ASSERT_FALSE(ec) << ec.message();
    ws->set_option(websocket::stream_base::decorator([&](websocket::request_type& req) {
      req.set(http::field::authorization, "Bearer " + probe.token());
      req.set(http::field::sec_websocket_protocol, api::kWsSubprotocol);
    }));
    ws->handshake("127.0.0.1", "/api/v1/ws", ec);
    ASSERT_FALSE(ec) << ec.message();
    ws->write(
        boost::asio::buffer(std::string(
            R"({"op":"subscribe","id":1,"topics":["status","pose","path","scan",)"
            R"("local_costmap","map","goal","events","obstacles"],"msg":{"throttle_ms":0}})")),
        ec);
    ASSERT_FALSE(ec) << ec.message();
    clients.push_back(std::move(ws));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // stalled: nothing read
  // All vanish at once: sockets closed without a close handshake.
  for (auto& ws : clients) {
    beast::error_code ec;
    ws->next_layer().socket().close(ec);
  }
  clients.clear();
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  runner.Stop();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

  const std::string metrics = probe.Get("/metrics").body();
  (*listener)->Stop();
  api.Shutdown();
  ioc.stop();
  for (auto& t : io_threads) t.join();

  const auto snap = runtime.snapshot();
  EXPECT_EQ(snap->loop.overruns, 0) << "worst tick " << snap->loop.max_tick_ms << " ms";
  EXPECT_NE(metrics.find("\nautochair_tick_overruns_total 0\n"), std::string::npos) << metrics;
  // 10 Hz held: the ticks the wall time allows, less the one in progress.
  EXPECT_GE(snap->state.tick, static_cast<std::int64_t>(seconds * 10) - 2)
      << "in " << seconds << " s";
}

// ---------------------------------------------------------------------------------------------
// 6. The host's half of the drive's heartbeat: a command goes to the drive on every tick,
// whatever the stack is doing, so the board's watchdog (hw/README.md) only ever expires when
// the host stops ticking. (tests/hw/serial/heartbeat_test.cc checks the wire and the board.)

class RecordingDrive final : public hw::DriveInterface {
 public:
  explicit RecordingDrive(std::unique_ptr<hw::DriveInterface> inner) : inner_(std::move(inner)) {}
  std::string_view name() const override { return "recording"; }
  void Send(const hw::JoystickCommand& c, nav::Time now) override {
    sends.push_back(now);
    inner_->Send(c, now);
  }
  std::optional<hw::WheelTicks> PollTicks(nav::Time now) override { return inner_->PollTicks(now); }
  hw::DriveStatus status(nav::Time now) const override {
    hw::DriveStatus s = inner_->status(now);
    if (fault) s.faults.push_back(hw::DriveFault::kBoardFault), s.detail = "test fault";
    return s;
  }
  std::vector<nav::Time> sends;
  bool fault = false;

 private:
  std::unique_ptr<hw::DriveInterface> inner_;
};

TEST(FaultInjectionTest, TheDriveGetsACommandEveryTickWhateverTheStackIsDoing) {
  NavScenario run(RoomWorld());
  ASSERT_TRUE(run.ok());
  auto drive = std::make_unique<RecordingDrive>(std::move(run.devices().drive));
  RecordingDrive& rec = *drive;
  run.devices().drive = std::move(drive);
  run.RunFor(1.0);  // idle, no command ever
  run.GoTo(nav::Pose2(9.0, 5.0, 0.0));
  run.RunFor(2.0);  // driving
  run.Post(StopCommand{"test", "test"});
  run.RunFor(1.0);  // e-stop latched
  run.Post(ResumeCommand{"test"});
  rec.fault = true;
  run.RunFor(1.0);  // a drive fault
  ASSERT_EQ(rec.sends.size(), 50u);
  for (std::size_t i = 1; i < rec.sends.size(); ++i) {
    EXPECT_NEAR(nav::ToSeconds(rec.sends[i] - rec.sends[i - 1]), kTick, 1e-9) << "send " << i;
  }
}

}  // namespace
}  // namespace autochair::server::testing
