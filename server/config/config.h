#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>

#include "nav/core/options.h"
#include "nav/core/status.h"
#include "server/http/http_server_options.h"
#include "server/runtime/runtime_options.h"

namespace autochair::server {

// Process-level settings of autochaird.
struct ServerOptions {
  HttpServerOptions http;
  std::string data_dir = "var";  // folder for the database and recordings (created if absent)

  template <class V>
  void VisitFields(V& v) {
    v.Section("http", http, "HTTP/WebSocket listener");
    v.Field("data_dir", data_dir, "data folder: database, recordings");
  }
};

struct LogOptions {
  std::string level = "info";  // least severe level written

  template <class V>
  void VisitFields(V& v) {
    v.OneOf("level", level, "least severe log level written",
            {"debug", "info", "warning", "error"});
  }
};

// What the simulated chair runs in (the embedded default when no real devices are configured).
struct SimOptions {
  std::string world = "office";  // a bundled world's name, or the path of a world JSON file
  int seed = 1;                  // fixes every random draw of the simulator

  template <class V>
  void VisitFields(V& v) {
    v.Field("world", world, "bundled world name or world file path");
    v.Field("seed", seed, "random seed of the simulator", nav::Range{0, 2147483647});
  }
};

// The whole configuration: one JSON file, every section optional, defaults = the paper's
// settings and the simulated chair. Later modules add their sections here.
struct Config {
  ServerOptions server;
  RuntimeOptions runtime;
  LogOptions log;
  SimOptions sim;

  template <class V>
  void VisitFields(V& v) {
    v.Section("server", server, "the process: listener, data folder");
    v.Section("runtime", runtime, "control loop rates");
    v.Section("log", log, "logging");
    v.Section("sim", sim, "the simulated chair and world");
  }
};

// Parses a config from JSON text; `source` names it in errors.
nav::Result<Config> ParseConfig(const std::string& text, const std::string& source);
// Reads and parses a config file; a missing or unreadable file is an error naming it.
nav::Result<Config> LoadConfigFile(const std::string& path);
// The config file at `path` (or the defaults when `path` is empty) with `overrides` (a JSON
// object of the same shape, from command-line flags) applied on top. Errors name the file, or
// "command line" for a bad override.
nav::Result<Config> LoadConfig(const std::string& path, const nlohmann::json& overrides);
// The effective config as pretty JSON (every key, defaults included).
std::string ConfigToJson(const Config& config);

}  // namespace autochair::server
