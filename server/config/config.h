#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>

#include "hw/driver/wheelchair_driver.h"
#include "hw/openni2/openni2_options.h"
#include "hw/rnet/rnet_drive.h"
#include "hw/serial/serial_drive.h"
#include "hw/sim/simulator.h"
#include "nav/core/chair_model.h"
#include "nav/core/options.h"
#include "nav/core/status.h"
#include "nav/perception/obstacle_memory.h"
#include "nav/perception/perception_options.h"
#include "server/api/api_options.h"
#include "server/http/http_server_options.h"
#include "server/runtime/nav_options.h"
#include "server/runtime/runtime_options.h"

namespace autochair::server {

// Process-level settings of autochaird.
struct ServerOptions {
  HttpServerOptions http;
  api::ApiOptions api;
  std::string data_dir = "var";  // folder for the database and recordings (created if absent)
  std::string web_dir;  // the browser app's folder; empty: found (server/http/static_site.h)

  template <class V>
  void VisitFields(V& v) {
    v.Section("http", http, "HTTP/WebSocket listener");
    v.Section("api", api, "REST and WebSocket API: limits, origins, teleop");
    v.Field("data_dir", data_dir, "data folder: database, recordings");
    v.Field("web_dir", web_dir, "browser app folder (web/); empty: ./web or beside the binary");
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

// Which devices the stack talks to. The embedded default is the simulated chair.
struct DevicesOptions {
  std::string camera = "sim";                 // "sim", "replay" (a recording folder), "openni2"
  std::string drive = "sim";                  // "sim", "serial" (joystick emulator board), "rnet"
  std::string replay_dir;                     // recording folder for camera "replay"
  bool replay_loop = true;                    // start the recording again at its end
  hw::serial::SerialDriveOptions serial;      // for drive "serial"
  hw::rnet::RnetDriveOptions rnet;            // for drive "rnet"
  hw::openni2::OpenNi2CameraOptions openni2;  // for camera "openni2"

  template <class V>
  void VisitFields(V& v) {
    v.OneOf("camera", camera, "camera source", {"sim", "replay", "openni2"});
    v.OneOf("drive", drive, "drive interface", {"sim", "serial", "rnet"});
    v.Field("replay_dir", replay_dir, "recording folder for camera \"replay\"");
    v.Field("replay_loop", replay_loop, "loop the recording");
    v.Section("serial", serial, "serial joystick emulator board");
    v.Section("rnet", rnet, "R-net joystick emulation over SocketCAN (no encoders)");
    v.Section("openni2", openni2,
              "OpenNI2 depth camera (Asus Xtion, PrimeSense, Orbbec Astra, Kinect v1)");
  }
  nav::Status Validate() const {
    if (camera == "replay" && replay_dir.empty()) {
      return nav::Status::Error("invalid_config", "camera \"replay\" needs replay_dir");
    }
    if (camera == "openni2" && !hw::openni2::OpenNi2Available()) {
      return nav::Status::Error("invalid_config",
                                "camera \"openni2\": this build has no OpenNI2 support (install "
                                "libopenni2-dev with deploy/setup, then re-run cmake and rebuild)");
    }
    return nav::Status::Ok();
  }
};

// The whole configuration: one JSON file, every section optional, defaults = the paper's
// settings and the simulated chair. Later modules add their sections here.
struct Config {
  ServerOptions server;
  RuntimeOptions runtime;
  LogOptions log;
  nav::ChairModel chair;
  DevicesOptions devices;
  hw::sim::SimulatorOptions sim;
  hw::DriverOptions driver;
  nav::perception::PerceptionOptions perception;
  nav::perception::ObstacleMemoryOptions obstacle_memory;
  NavOptions nav;

  template <class V>
  void VisitFields(V& v) {
    v.Section("server", server, "the process: listener, data folder");
    v.Section("runtime", runtime, "control loop rates");
    v.Section("log", log, "logging");
    v.Section("chair", chair, "the chair's geometry and drive limits");
    v.Section("devices", devices, "camera and drive sources");
    v.Section("sim", sim, "the simulated chair and world");
    v.Section("driver", driver, "velocity to joystick driver");
    v.Section("perception", perception, "depth frames to obstacles");
    v.Section("obstacle_memory", obstacle_memory, "3D obstacle memory (OctoMap)");
    v.Section("nav", nav, "navigation: costmaps, planner, controller, navigator, safety gate");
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
