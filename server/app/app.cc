#include "server/app/app.h"

#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/program_options.hpp>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "maps/database.h"
#include "nav/core/clock.h"
#include "nav/core/log.h"
#include "server/app/data_dir.h"
#include "server/config/config.h"
#include "server/http/http_listener.h"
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

Options)";

int Fail(const std::string& message, int code) {
  std::cerr << "autochaird: " << message << "\n";
  return code;
}

// Runs the server until SIGINT or SIGTERM. Order matters: nothing touches the disk before the
// port is bound, so a bad config or a port in use leaves the data folder as it was.
int Serve(const Config& config, const std::string& record_dir) {
  nav::LogLevel level = nav::LogLevel::kInfo;
  nav::ParseLogLevel(config.log.level, &level);
  nav::SetMinLogLevel(level);

  boost::asio::io_context ioc(1);
  RequestHandler handler;
  auto listener = HttpListener::Open(ioc, config.server.http, handler);
  if (!listener.ok()) return Fail(listener.status().message(), 1);

  // The world and devices load before the data folder is touched: a bad world changes nothing.
  nav::WallClock clock;
  Runtime runtime(config.runtime, clock);
  auto devices = BuildStack(config, runtime, clock.Now());
  if (!devices.ok()) return Fail(devices.status().message(), 1);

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
  RealtimeRunner runner(runtime);
  runner.Start();
  LOG_INFO("runtime") << "ticking at " << config.runtime.control_hz << " Hz";

  boost::asio::signal_set signals(ioc, SIGINT, SIGTERM);
  signals.async_wait([&](const boost::system::error_code& ec, int signal) {
    if (ec) return;
    LOG_INFO("main") << "signal " << signal << ": stopping";
    (*listener)->Stop();
    ioc.stop();
  });
  (*listener)->Start();
  const unsigned short port = (*listener)->port();
  LOG_INFO("http") << "listening on " << config.server.http.bind_address << ":" << port;
  std::cout << "autochaird is running: open http://localhost:" << port << std::endl;

  ioc.run();
  runner.Stop();
  LOG_INFO("main") << "stopped";
  return 0;
}

}  // namespace

int RunAutochaird(const std::vector<std::string>& args) {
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
