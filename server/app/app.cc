#include "server/app/app.h"

#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/program_options.hpp>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include <thread>

#include "maps/accounts.h"
#include "maps/database.h"
#include "maps/map_store.h"
#include "nav/core/clock.h"
#include "nav/core/log.h"
#include "server/api/api_server.h"
#include "server/app/calibrate_camera.h"
#include "server/app/data_dir.h"
#include "server/app/doctor.h"
#include "server/app/service_notifier.h"
#include "server/config/config.h"
#include "server/http/http_listener.h"
#include "server/http/static_site.h"
#include "server/runtime/devices.h"
#include "server/runtime/realtime_runner.h"
#include "server/runtime/runtime.h"
#include "server/runtime/stack.h"
#include "server/runtime/stages/recorder_stage.h"

namespace autochair::server {
namespace {

namespace po = boost::program_options;

constexpr const char* kUsage = R"(autochaird: the onboard server of a self-driving wheelchair.

Usage:
  autochaird [options]              run the server (default: the simulated chair)
  autochaird --print-config [...]   print the effective config (defaults included) as JSON
  autochaird --check-config FILE    validate a config file and exit
  autochaird token create --role R --name N [--data-dir D]
                                    create a bearer token (printed once; stored hashed)
  autochaird token revoke --name N [--data-dir D]
                                    revoke every token of an account
  autochaird calibrate-camera [--config F] [--frames N] [--write]
                                    measure the camera mount from the floor (see its --help)
  autochaird doctor [--config F] [--data-dir D] [--seconds S] [--json]
                                    check camera, drive, storage, config and clock

)";

int Fail(const std::string& message, int code) {
  std::cerr << "autochaird: " << message << "\n";
  return code;
}

// The first start has no account: print an operator token once (only its hash is stored).
nav::Status PrintFirstToken(maps::AccountStore& accounts, const api::ApiOptions& options) {
  if (!options.print_first_token) return nav::Status::Ok();
  auto count = accounts.List();
  if (!count.ok()) return count.status();
  if (!count->empty()) return nav::Status::Ok();
  auto token = accounts.CreateToken("operator", maps::Role::kOperator, "first start");
  if (!token.ok()) return token.status();
  std::cout << "autochaird: first start: operator token (shown once, store it now):\n  " << *token
            << std::endl;
  return nav::Status::Ok();
}

// `autochaird token create|revoke ...`: works on the data folder's database, also while the
// server runs (SQLite WAL).
int TokenCommand(const std::vector<std::string>& args) {
  po::options_description options("token options");
  options.add_options()                                                          //
      ("role", po::value<std::string>(), "operator, rider or viewer (create)")   //
      ("name", po::value<std::string>(), "account name")                         //
      ("config", po::value<std::string>(), "config file (for its data folder)")  //
      ("data-dir", po::value<std::string>(), "data folder (default: the config's)");
  if (args.size() < 2 || (args[1] != "create" && args[1] != "revoke")) {
    return Fail("usage: autochaird token create --role R --name N | token revoke --name N", 2);
  }
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(std::vector<std::string>(args.begin() + 2, args.end()))
                  .options(options)
                  .run(),
              vm);
  } catch (const po::error& e) {
    return Fail(std::string(e.what()) + " (see --help)", 2);
  }
  if (!vm.count("name")) return Fail("token " + args[1] + " needs --name", 2);
  nlohmann::json overrides = nlohmann::json::object();
  if (vm.count("data-dir")) overrides["server"]["data_dir"] = vm["data-dir"].as<std::string>();
  auto config = LoadConfig(vm.count("config") ? vm["config"].as<std::string>() : "", overrides);
  if (!config.ok()) return Fail(config.status().message(), 2);
  std::optional<maps::Role> role;
  if (args[1] == "create") {
    if (!vm.count("role")) return Fail("token create needs --role operator|rider|viewer", 2);
    role = maps::ParseRole(vm["role"].as<std::string>());
    if (!role) return Fail("--role must be operator, rider or viewer", 2);
  }
  if (auto s = PrepareDataDir(config->server.data_dir); !s.ok()) return Fail(s.message(), 1);
  auto db = maps::Database::Open(
      (std::filesystem::path(config->server.data_dir) / "autochair.db").string(),
      maps::BundledMigrations());
  if (!db.ok()) return Fail(db.status().message(), 1);
  maps::AccountStore accounts(**db);
  const std::string name = vm["name"].as<std::string>();
  if (role) {
    auto token = accounts.CreateToken(name, *role, "command line");
    if (!token.ok()) return Fail(token.status().message(), 1);
    std::cout << *token << std::endl;
    return 0;
  }
  if (auto s = accounts.Revoke(name, "command line"); !s.ok()) return Fail(s.message(), 1);
  std::cout << "revoked every token of " << name << std::endl;
  return 0;
}

// Runs the server until SIGINT or SIGTERM. Order matters: nothing touches the disk before the
// port is bound, so a bad config or a port in use leaves the data folder as it was.
int Serve(const Config& config, const std::string& record_dir) {
  nav::LogLevel level = nav::LogLevel::kInfo;
  nav::ParseLogLevel(config.log.level, &level);
  nav::SetMinLogLevel(level);

  const int threads = config.server.http.threads;
  boost::asio::io_context ioc(threads);
  // The listener binds with a placeholder handler; the API replaces it before accepting.
  struct Forwarding final : RequestHandler {
    const RequestHandler* target = nullptr;
    Response Handle(const Request& r, const ClientInfo& c) const override {
      return target ? target->Handle(r, c) : RequestHandler::Handle(r, c);
    }
    std::size_t BodyLimit(const Request& r) const override {
      return target ? target->BodyLimit(r) : 0;
    }
    std::optional<Response> CheckUpgrade(const Request& r, const ClientInfo& c) const override {
      return target ? target->CheckUpgrade(r, c) : RequestHandler::CheckUpgrade(r, c);
    }
    void TakeWebSocket(boost::beast::tcp_stream s, Request r, const ClientInfo& c) const override {
      if (target) target->TakeWebSocket(std::move(s), std::move(r), c);
    }
    void TakeSecureWebSocket(TlsStream s, Request r, const ClientInfo& c) const override {
      if (target) target->TakeSecureWebSocket(std::move(s), std::move(r), c);
    }
  } handler;
  auto listener = HttpListener::Open(ioc, config.server.http, handler);
  if (!listener.ok()) return Fail(listener.status().message(), 1);

  // The world and devices load before the data folder is touched: a bad world changes nothing.
  nav::WallClock clock;
  Runtime runtime(config.runtime, clock);
  auto devices = BuildStack(config, runtime, clock.Now());
  if (!devices.ok()) return Fail(devices.status().message(), 1);
  // Ticking on the wall clock: the simulated camera renders on its own thread, like a real one.
  UseAsyncSimCamera(**devices, config.sim);

  if (!record_dir.empty()) {
    auto recorder = RecorderStage::Create(record_dir);
    if (!recorder.ok()) return Fail(recorder.status().message(), 1);
    runtime.AddStage(std::move(recorder).value());
    LOG_INFO("recorder") << "recording camera frames to " << record_dir;
  }
  if (auto s = PrepareDataDir(config.server.data_dir); !s.ok()) return Fail(s.message(), 1);
  const std::string db_path =
      (std::filesystem::path(config.server.data_dir) / "autochair.db").string();
  auto db = maps::Database::Open(db_path, maps::BundledMigrations());
  if (!db.ok()) return Fail(db.status().message(), 1);
  LOG_INFO("storage") << "database " << db_path << " at schema version " << (*db)->schema_version();
  maps::MapStore store(**db);
  maps::AccountStore accounts(**db);
  if (auto s = PrintFirstToken(accounts, config.server.api); !s.ok()) return Fail(s.message(), 1);

  api::ApiServer api(ioc, config.server.api, runtime, store, accounts,
                     static_cast<std::size_t>(config.server.http.body_limit_bytes));
  // The browser app, served from memory; every other request goes to the API.
  const std::optional<StaticSite> site = LoadWebApp(config.server.web_dir);
  StaticSiteHandler site_handler(site ? &*site : nullptr, api);
  handler.target = &site_handler;
  if (auto s = api.LoadActiveMap("startup"); !s.ok()) {
    LOG_WARNING("storage") << "active map not loaded: " << s.message();
  }
  runtime.set_sample_listener([&](std::shared_ptr<const Snapshot> sample, double sample_ms) {
    api.OnSample(std::move(sample), sample_ms);
  });
  // Under systemd: the watchdog is pinged from the tick while ticks are at most two periods
  // apart, so a stalled control loop gets the service restarted.
  ServiceNotifier notifier(std::chrono::duration_cast<ServiceNotifier::Clock::duration>(
      2 * std::chrono::duration<double>(1.0 / config.runtime.control_hz)));
  RealtimeRunner runner(runtime);
  runner.set_after_tick([&] {
    api.OnTick(runtime.snapshot());
    notifier.OnTick(ServiceNotifier::Clock::now());
  });
  runner.Start();
  LOG_INFO("runtime") << "ticking at " << config.runtime.control_hz << " Hz";

  boost::asio::signal_set signals(ioc, SIGINT, SIGTERM);
  signals.async_wait([&](const boost::system::error_code& ec, int signal) {
    if (ec) return;
    LOG_INFO("main") << "signal " << signal << ": stopping";
    notifier.Stopping();
    (*listener)->Stop();
    api.Shutdown();
    ioc.stop();
  });
  (*listener)->Start();
  const unsigned short port = (*listener)->port();
  LOG_INFO("http") << "listening on " << config.server.http.bind_address << ":" << port;
  std::cout << "autochaird is running: open " << ((*listener)->tls() ? "https" : "http")
            << "://localhost:" << port << std::endl;
  notifier.Ready("listening on " + config.server.http.bind_address + ":" + std::to_string(port) +
                 ", ticking at " + std::to_string(static_cast<int>(config.runtime.control_hz)) +
                 " Hz");

  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back([&ioc] { ioc.run(); });
  ioc.run();
  for (auto& t : pool) t.join();
  runner.Stop();
  LOG_INFO("main") << "stopped";
  return 0;
}

}  // namespace

int RunAutochaird(const std::vector<std::string>& args) {
  if (!args.empty() && args[0] == "token") return TokenCommand(args);
  if (!args.empty() && args[0] == "calibrate-camera") {
    return CalibrateCameraCommand(args, std::cout, std::cerr);
  }
  if (!args.empty() && args[0] == "doctor") return DoctorCommand(args, std::cout, std::cerr);
  po::options_description options("Options");
  options.add_options()                                                              //
      ("help,h", "show this help")                                                   //
      ("config", po::value<std::string>(), "config file (JSON); default: built-in")  //
      ("world", po::value<std::string>(), "simulated world: bundled name or file")   //
      ("port", po::value<int>(), "HTTP port (0 = any free port)")                    //
      ("data-dir", po::value<std::string>(), "data folder (database, recordings)")   //
      ("seed", po::value<int>(), "simulator random seed")                            //
      ("record", po::value<std::string>(),
       "record camera frames into a new folder (TUM layout)")  //
      ("print-config", "print the effective config and exit")  //
      ("check-config", po::value<std::string>(), "validate a config file and exit");

  po::variables_map vm;
  try {
    po::store(po::command_line_parser(args).options(options).run(), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    return Fail(std::string(e.what()) + " (see --help)", 2);
  }
  if (vm.count("help")) {
    std::cout << kUsage << options;
    return 0;
  }
  if (vm.count("check-config")) {
    const std::string path = vm["check-config"].as<std::string>();
    auto config = LoadConfigFile(path);
    if (!config.ok()) return Fail(config.status().message(), 2);
    std::cout << path << ": ok\n";
    return 0;
  }

  nlohmann::json overrides = nlohmann::json::object();
  if (vm.count("port")) overrides["server"]["http"]["port"] = vm["port"].as<int>();
  if (vm.count("data-dir")) overrides["server"]["data_dir"] = vm["data-dir"].as<std::string>();
  if (vm.count("world")) overrides["sim"]["world"] = vm["world"].as<std::string>();
  if (vm.count("seed")) overrides["sim"]["seed"] = vm["seed"].as<int>();
  const std::string config_path = vm.count("config") ? vm["config"].as<std::string>() : "";
  auto config = LoadConfig(config_path, overrides);
  if (!config.ok()) return Fail(config.status().message(), 2);

  if (vm.count("print-config")) {
    std::cout << ConfigToJson(*config);
    return 0;
  }
  return Serve(*config, vm.count("record") ? vm["record"].as<std::string>() : "");
}

}  // namespace autochair::server
