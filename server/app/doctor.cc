#include "server/app/doctor.h"

#include <fcntl.h>
#include <sqlite3.h>
#include <sys/statvfs.h>
#include <sys/timex.h>
#include <unistd.h>

#include <algorithm>
#include <boost/program_options.hpp>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <exception>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <memory>
#include <optional>
#include <ostream>
#include <set>
#include <sstream>
#include <thread>

#include "hw/replay/recording.h"
#include "hw/rnet/rnet_drive.h"
#include "hw/serial/serial_drive.h"
#include "maps/database.h"
#include "maps/migration.h"
#include "nav/core/clock.h"
#include "nav/core/log.h"
#include "nav/core/time.h"
#include "server/config/config.h"
#include "server/runtime/devices.h"
#include "server/runtime/thread_priority.h"

namespace autochair::server {
namespace {

namespace fs = std::filesystem;
namespace po = boost::program_options;
using std::chrono::milliseconds;

constexpr const char* kUsage =
    R"(autochaird doctor: checks an installation: config, camera, drive, storage and clock.

Each check prints ok, warn or fail with what it found, and a hint for what is not ok. The
camera and the drive are polled for --seconds on the wall clock; the drive is sent NEUTRAL
commands only (the chair does not move). Stop autochaird first: the serial port and a USB
camera serve one process at a time. Exit status: 0 no check failed, 1 a check failed, 2 bad
command line.

Usage:
  autochaird doctor [--config F] [--data-dir D] [--seconds S] [--json]

)";

// Below these the chair cannot record or keep map versions for long.
constexpr double kWarnFreeBytes = 1e9;
constexpr double kFailFreeBytes = 100e6;
// The oldest plausible system date: a clock before it was never set (no RTC battery, no NTP).
constexpr int kMinYear = 2024;
// How often the device checks poll: a 30 Hz camera's every frame, a drive's every report.
constexpr milliseconds kCameraPollPeriod{5};
constexpr milliseconds kDrivePollPeriod{10};
// The driver's 10 Hz command rate: the serial board's watchdog (300 ms) and R-net's command
// timeout (300 ms) both expect a command at least this often.
constexpr milliseconds kNeutralPeriod{100};

int Fail(std::ostream& err, const std::string& message, int code) {
  err << "autochaird: doctor: " << message << "\n";
  return code;
}

std::string Fixed(double value, int decimals) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(decimals) << value;
  return s.str();
}

std::string Bytes(double bytes) {
  if (bytes >= 1e9) return Fixed(bytes / 1e9, 1) + " GB";
  return Fixed(bytes / 1e6, 0) + " MB";
}

bool Contains(const std::string& text, const char* part) {
  return text.find(part) != std::string::npos;
}

// Collects a check's findings: the detail joins them, the status is the worst.
class CheckBuilder {
 public:
  explicit CheckBuilder(std::string name) { check_.name = std::move(name); }
  void Ok(const std::string& finding) { findings_.push_back(finding); }
  void Warn(const std::string& finding, const std::string& hint) {
    Add(CheckStatus::kWarn, finding, hint);
  }
  void Fail(const std::string& finding, const std::string& hint) {
    Add(CheckStatus::kFail, finding, hint);
  }
  // One more hint for the finding just added.
  void Hint(const std::string& hint) {
    if (std::find(check_.hints.begin(), check_.hints.end(), hint) == check_.hints.end()) {
      check_.hints.push_back(hint);
    }
  }
  nlohmann::json& metrics() { return check_.metrics; }
  DoctorCheck Finish() {
    std::string detail;
    for (const std::string& f : findings_) detail += (detail.empty() ? "" : ", ") + f;
    check_.detail = detail;
    return std::move(check_);
  }

 private:
  void Add(CheckStatus status, const std::string& finding, const std::string& hint) {
    findings_.push_back(finding);
    if (!hint.empty()) Hint(hint);
    check_.status = std::max(check_.status, status);
  }

  DoctorCheck check_;
  std::vector<std::string> findings_;
};

// Watches one thread's steady clock: every sample must be at or after the one before.
struct SteadyWatch {
  std::chrono::steady_clock::time_point last{};
  std::uint64_t samples = 0;
  std::uint64_t backwards = 0;
  double worst_backwards_s = 0.0;

  void Sample() {
    const auto now = std::chrono::steady_clock::now();
    if (samples > 0 && now < last) {
      ++backwards;
      worst_backwards_s =
          std::max(worst_backwards_s, std::chrono::duration<double>(last - now).count());
    } else {
      last = now;
    }
    ++samples;
  }
  void Merge(const SteadyWatch& other) {
    samples += other.samples;
    backwards += other.backwards;
    worst_backwards_s = std::max(worst_backwards_s, other.worst_backwards_s);
  }
};

DoctorCheck NotChecked(const std::string& name) {
  CheckBuilder b(name);
  b.Fail("not checked: the config did not load",
         "fix the config first, then run autochaird doctor again");
  return b.Finish();
}

// A check never takes the process down: what escapes it is a failed check.
DoctorCheck Guarded(const std::string& name, const std::function<DoctorCheck()>& check) {
  try {
    return check();
  } catch (const std::exception& e) {
    CheckBuilder b(name);
    b.Fail(std::string("internal error: ") + e.what(), "report this with the config used");
    return b.Finish();
  }
}

// ---------------------------------------------------------------------------------------------
// config

DoctorCheck CheckConfig(const std::string& path, const nav::Result<Config>& config) {
  CheckBuilder b("config");
  b.metrics()["source"] = path.empty() ? "built-in" : path;
  if (!config.ok()) {
    b.Fail(config.status().message(),
           path.empty() ? "a command-line flag is invalid: see autochaird doctor --help"
                        : "`autochaird --check-config " + path +
                              "` shows the same error; `autochaird --print-config` prints every "
                              "key with its default");
    return b.Finish();
  }
  const DevicesOptions& d = config->devices;
  b.metrics()["camera"] = d.camera;
  b.metrics()["drive"] = d.drive;
  b.metrics()["data_dir"] = config->server.data_dir;
  b.Ok((path.empty() ? std::string("built-in defaults") : path + " valid") + ": camera " +
       d.camera + ", drive " + d.drive + ", data folder " + config->server.data_dir);
  return b.Finish();
}

// OpenDevices opens the camera and the drive together and fails as a whole when either does.
// Each device check therefore opens its own device with the other one simulated (on the bundled
// default world when the simulation is not the device under test), so a missing drive never
// hides the camera's state and vice versa.
Config WithOnlyDevice(const Config& config, bool camera) {
  Config c = config;
  if (camera) {
    c.devices.drive = "sim";
  } else {
    c.devices.camera = "sim";
  }
  const std::string& tested = camera ? config.devices.camera : config.devices.drive;
  if (tested != "sim") c.sim = hw::sim::SimulatorOptions{};
  return c;
}

// ---------------------------------------------------------------------------------------------
// camera

// What the frames of one run looked like.
struct FrameStats {
  std::uint64_t frames = 0;
  nav::Time first_stamp{};
  nav::Time last_stamp{};
  std::uint64_t not_increasing = 0;  // stamps at or before the previous frame's
  std::uint64_t sequence_gaps = 0;   // frames the camera numbered but never delivered
  std::optional<std::uint64_t> last_sequence;
  std::uint64_t wrong_size = 0;    // not the configured width x height
  std::uint64_t inconsistent = 0;  // buffers that do not match their own size
  nav::CameraIntrinsics first;     // the first frame's intrinsics
  double valid_pixels = 0.0;       // depth within the configured min..max range
  double pixels = 0.0;
  double max_latency_s = 0.0;  // poll time minus stamp, worst

  void Observe(const nav::RgbdFrame& f, nav::Time now, const nav::CameraIntrinsics& expected) {
    if (frames == 0) {
      first_stamp = f.stamp;
      first = f.intrinsics;
    } else if (f.stamp <= last_stamp) {
      ++not_increasing;
    }
    if (last_sequence && f.sequence > *last_sequence + 1) {
      sequence_gaps += f.sequence - *last_sequence - 1;
    }
    last_sequence = f.sequence;
    if (frames == 0 || f.stamp > last_stamp) last_stamp = f.stamp;
    ++frames;
    max_latency_s = std::max(max_latency_s, nav::ToSeconds(now - f.stamp));
    if (f.intrinsics.width != expected.width || f.intrinsics.height != expected.height) {
      ++wrong_size;
    }
    if (!f.HasConsistentSize()) {
      ++inconsistent;
      return;
    }
    const auto lo = static_cast<std::uint16_t>(std::lround(1000.0 * expected.min_range));
    const double hi = 1000.0 * expected.max_range;
    std::size_t valid = 0;
    for (const std::uint16_t d : f.depth_mm) valid += (d != 0 && d >= lo && d <= hi) ? 1 : 0;
    valid_pixels += static_cast<double>(valid);
    pixels += static_cast<double>(f.depth_mm.size());
  }
};

// The rate the configured camera should deliver, Hz; 0 when unknown.
double ExpectedCameraHz(const Config& config) {
  if (config.devices.camera == "sim") return config.sim.camera_hz;
  if (config.devices.camera == "openni2") return config.devices.openni2.fps;
  auto index = hw::ReadRecordingIndex(config.devices.replay_dir);
  if (!index.ok() || index->frames.size() < 2) return 0.0;
  const double span = index->frames.back().timestamp_s - index->frames.front().timestamp_s;
  return span > 0 ? static_cast<double>(index->frames.size() - 1) / span : 0.0;
}

std::string CameraMissingHint(const Config& config) {
  const DevicesOptions& d = config.devices;
  if (d.camera == "openni2") {
    return "check the USB cable and port (a USB port of its own, no passive hub; `lsusb` must "
           "list the camera) and udev permissions (the udev rules of libopenni2-0, or a rule "
           "giving the user autochaird runs as access to the device); " +
           (d.openni2.uri.empty() ? std::string("devices.openni2.uri is empty: the first device")
                                  : "devices.openni2.uri is '" + d.openni2.uri + "'");
  }
  if (d.camera == "replay") {
    std::error_code ec;
    if (!fs::exists(d.replay_dir, ec)) {
      return "recording folder missing: devices.replay_dir is '" + d.replay_dir +
             "' (`autochaird --record DIR` makes one)";
    }
    return "'" + d.replay_dir +
           "' is not a complete recording: it needs camera.json, frames.txt and the images "
           "frames.txt lists (hw/README.md, Recordings)";
  }
  return "the simulated camera delivered nothing: check sim.world and sim.camera";
}

DoctorCheck CheckCamera(const Config& config, double seconds, SteadyWatch& watch) {
  CheckBuilder b("camera");
  b.metrics()["source"] = config.devices.camera;
  const Config isolated = WithOnlyDevice(config, /*camera=*/true);
  const nav::CameraIntrinsics& expected = config.sim.camera.intrinsics;
  const double expected_hz = ExpectedCameraHz(config);
  b.metrics()["expected_rate_hz"] = expected_hz;
  b.metrics()["expected_width"] = expected.width;
  b.metrics()["expected_height"] = expected.height;

  nav::WallClock clock;
  auto opened = OpenDevices(isolated, clock.Now());
  if (!opened.ok()) {
    b.metrics()["found"] = false;
    b.Fail("not found: " + opened.status().message(), CameraMissingHint(config));
    return b.Finish();
  }
  Devices& d = **opened;
  // As the server runs it: the simulated camera renders on its own thread (ordinary priority
  // here, a check needs no real time).
  UseAsyncSimCamera(d, isolated.sim, ThreadPriority{});
  const std::string name(d.camera->name());
  b.metrics()["name"] = name;

  FrameStats stats;
  const nav::Time start = clock.Now();
  const nav::Time end = start + nav::FromSeconds(seconds);
  for (;;) {
    watch.Sample();
    const nav::Time now = clock.Now();
    if (now >= end) break;
    if (d.simulator) d.simulator->AdvanceTo(now);
    if (auto frame = d.camera->Poll(now)) stats.Observe(*frame, now, expected);
    std::this_thread::sleep_for(kCameraPollPeriod);
  }
  const hw::CameraStatus status = d.camera->status();
  const double elapsed = nav::ToSeconds(clock.Now() - start);

  nlohmann::json& m = b.metrics();
  m["found"] = true;
  m["connected"] = status.connected;
  m["frames"] = stats.frames;
  m["driver_errors"] = status.errors;
  m["seconds"] = elapsed;
  if (stats.frames == 0) {
    b.Fail(name + ": " + (status.connected ? "found" : "not connected") + ", no frame in " +
               Fixed(elapsed, 1) + " s" + (status.detail.empty() ? "" : " (" + status.detail + ")"),
           CameraMissingHint(config));
    return b.Finish();
  }
  b.Ok(name + ": " + std::to_string(stats.frames) + " frames in " + Fixed(elapsed, 1) + " s");

  // Frame rate, from the camera's own stamps (the poll's timing would add its jitter).
  const double span = nav::ToSeconds(stats.last_stamp - stats.first_stamp);
  const double rate =
      stats.frames >= 2 && span > 0 ? static_cast<double>(stats.frames - 1) / span : 0.0;
  m["rate_hz"] = rate;
  const std::string configured =
      expected_hz > 0 ? " (configured " + Fixed(expected_hz, 1) + " Hz)" : " (configured: unknown)";
  if (stats.frames < 2 || span <= 0) {
    b.Fail("a single frame: no frame rate" + configured,
           "the camera stopped after one frame: see its detail, and run the check longer");
  } else if (expected_hz > 0 && rate < 0.5 * expected_hz) {
    b.Fail(Fixed(rate, 1) + " Hz" + configured,
           "frames arrive far slower than configured: a busy CPU (`top`), short USB bandwidth "
           "(one camera per USB controller, no hub) or a wrong rate in the config");
  } else if (expected_hz > 0 && rate < 0.8 * expected_hz) {
    b.Warn(Fixed(rate, 1) + " Hz" + configured,
           "frames arrive slower than configured: a busy CPU (`top`), short USB bandwidth (one "
           "camera per USB controller, no hub) or a wrong rate in the config");
  } else if (expected_hz > 0 && rate > 1.5 * expected_hz) {
    b.Warn(Fixed(rate, 1) + " Hz" + configured,
           "frames arrive faster than configured: set the configured rate (sim.camera_hz, "
           "devices.openni2.fps) to the camera's");
  } else {
    b.Ok(Fixed(rate, 1) + " Hz" + configured);
  }
  if (!status.connected) {
    b.Fail("disconnected at the end" + (status.detail.empty() ? "" : " (" + status.detail + ")"),
           CameraMissingHint(config));
  }

  // Size: perception is built with sim.camera.intrinsics, whatever the camera.
  const std::string size =
      std::to_string(stats.first.width) + "x" + std::to_string(stats.first.height);
  const std::string wanted = std::to_string(expected.width) + "x" + std::to_string(expected.height);
  m["width"] = stats.first.width;
  m["height"] = stats.first.height;
  m["wrong_size_frames"] = stats.wrong_size;
  if (stats.wrong_size > 0) {
    b.Fail(std::to_string(stats.wrong_size) + " frames of " + size + ", configured " + wanted,
           "perception is built for sim.camera.intrinsics (" + wanted +
               "): set it to the camera's resolution and intrinsics" +
               (config.devices.camera == "openni2"
                    ? std::string(", or devices.openni2.width/height to match it")
                    : std::string()));
  } else {
    const auto off = [](double a, double b) { return std::abs(a - b) > 0.01 * std::abs(b); };
    const nav::CameraIntrinsics& f = stats.first;
    if (off(f.fx, expected.fx) || off(f.fy, expected.fy) || off(f.cx, expected.cx) ||
        off(f.cy, expected.cy)) {
      b.Warn(size + " as configured but fx/fy/cx/cy " + Fixed(f.fx, 1) + "/" + Fixed(f.fy, 1) +
                 "/" + Fixed(f.cx, 1) + "/" + Fixed(f.cy, 1) + " differ from the configured",
             "perception projects depth with sim.camera.intrinsics: copy the camera's fx, fy, "
             "cx, cy into it");
    } else {
      b.Ok(size + " as configured");
    }
  }
  if (stats.inconsistent > 0) {
    b.Fail(std::to_string(stats.inconsistent) + " frames whose buffers do not match their size",
           "the camera driver delivers malformed frames: update or report the driver");
  }

  // Depth: the fraction of pixels perception can use.
  const double valid = stats.pixels > 0 ? stats.valid_pixels / stats.pixels : 0.0;
  m["valid_depth_fraction"] = valid;
  const std::string valid_text = Fixed(100.0 * valid, 0) + "% valid depth";
  const std::string valid_hint =
      "few depth pixels within sim.camera.intrinsics' min_range..max_range: the lens may be "
      "covered or dirty, the camera facing open space or a surface closer than min_range, or "
      "blinded by sunlight";
  if (valid < 0.01) {
    b.Fail(valid_text, valid_hint);
  } else if (valid < 0.2) {
    b.Warn(valid_text, valid_hint);
  } else {
    b.Ok(valid_text);
  }

  m["timestamps_not_increasing"] = stats.not_increasing;
  m["sequence_gaps"] = stats.sequence_gaps;
  m["max_latency_ms"] = 1000.0 * stats.max_latency_s;
  if (stats.not_increasing > 0) {
    b.Fail(std::to_string(stats.not_increasing) + " timestamps not increasing",
           "the camera's timestamps went backwards or repeated: a driver or clock problem; the "
           "stack cannot order such frames");
  } else {
    b.Ok("timestamps increasing");
  }
  if (status.errors > 0) {
    b.Warn(std::to_string(status.errors) + " frames rejected by the driver" +
               (status.detail.empty() ? "" : " (" + status.detail + ")"),
           "the driver dropped frames (bad size, decode errors): see the detail and the log");
  }
  return b.Finish();
}

// ---------------------------------------------------------------------------------------------
// drive

std::string SerialOpenHint(const Config& config, const std::string& message) {
  const std::string& dev = config.devices.serial.device;
  const std::string dialout =
      "add the user autochaird runs as to the dialout group (`sudo usermod -aG dialout USER`, "
      "then log in again)";
  if (Contains(message, "Permission denied")) return "permission denied on " + dev + ": " + dialout;
  if (Contains(message, "busy") || Contains(message, "exclusive")) {
    return dev +
           " is in use, probably by a running autochaird: stop it first (`sudo systemctl stop "
           "autochaird`); the port is opened exclusively";
  }
  if (Contains(message, "not a serial device")) {
    return dev +
           " is not a serial device: devices.serial.device must name the board's "
           "USB-serial adapter (`ls -l /dev/serial/by-id/`)";
  }
  return "check devices.serial.device ('" + dev +
         "'): is the board's USB-serial adapter plugged in? `ls -l /dev/serial/by-id/` lists "
         "adapters, and a udev symlink such as /dev/autochair-drive keeps its name; if it exists "
         "but cannot be opened, " +
         dialout;
}

std::string BringUpCanHint(const std::string& iface) {
  return "bring the bus up: `sudo ip link set " + iface +
         " up type can bitrate 125000 restart-ms 100` (the USB-CAN adapter must be plugged in; "
         "`ip -details link show " +
         iface + "` shows its state)";
}

std::string DriveFaultHint(const Config& config, hw::DriveFault fault, const std::string& detail) {
  const std::string& drive = config.devices.drive;
  const std::string& iface = config.devices.rnet.interface;
  switch (fault) {
    case hw::DriveFault::kBoardSilent:
      if (drive == "rnet") {
        return "no other node heard on the R-net bus: is the chair switched on? check the cable "
               "to the adapter (CAN_H white, CAN_L blue, ground black) and the bitrate (125000)";
      }
      return "the port opened but no valid frame came from the board: check the board is "
             "powered, the baud rate (devices.serial.baud = " +
             std::to_string(config.devices.serial.baud) + ", the firmware's) and the TX/RX wires";
    case hw::DriveFault::kBoardFault:
      return "the board reports a fault (see the detail): check the chair's controller "
             "(display, error beeps), then power-cycle the chair";
    case hw::DriveFault::kLinkError:
      if (drive == "rnet") {
        if (Contains(detail, "bus-off")) {
          return "the CAN controller went bus-off: check the wiring, the termination and that "
                 "the bitrate is 125000; " +
                 BringUpCanHint(iface);
        }
        if (Contains(detail, "two joysticks")) {
          return "another node sends on our joystick id: the chair's own joystick module "
                 "(hw/README.md, R-net, known limitation)";
        }
        if (Contains(detail, "flooded")) {
          return "no node acknowledges our frames or the bus is saturated: is the chair on, "
                 "and the adapter on the R-net cable?";
        }
        if (Contains(detail, "modprobe")) {
          return "this kernel has no CAN support loaded: `sudo modprobe can_raw` (and the "
                 "adapter's driver, e.g. gs_usb or peak_usb), then " +
                 BringUpCanHint(iface);
        }
        return BringUpCanHint(iface);
      }
      if (drive == "serial") {
        return "the serial link failed: re-plug the USB adapter; if the board never hears the "
               "host (its watchdog stays expired) check its RX wire";
      }
      return "the drive link failed: see the detail";
    case hw::DriveFault::kContact:
      return "the simulated chair touches something at its start: choose another sim.start";
    case hw::DriveFault::kEncoderFrozen:
    case hw::DriveFault::kEncoderJump:
      return "the encoders misbehave: check their cables and connectors";
    case hw::DriveFault::kNone:
      break;
  }
  return "";
}

std::string FaultNames(const std::set<hw::DriveFault>& faults) {
  std::string names;
  for (hw::DriveFault f : faults)
    names += (names.empty() ? "" : ", ") + std::string(hw::DriveFaultName(f));
  return names;
}

DoctorCheck CheckDrive(const Config& config, double seconds, SteadyWatch& watch) {
  CheckBuilder b("drive");
  const std::string& kind = config.devices.drive;
  b.metrics()["source"] = kind;
  const Config isolated = WithOnlyDevice(config, /*camera=*/false);

  nav::WallClock clock;
  auto opened = OpenDevices(isolated, clock.Now());
  if (!opened.ok()) {
    const std::string message = opened.status().message();
    b.metrics()["found"] = false;
    b.Fail("not found: " + message,
           kind == "serial" ? SerialOpenHint(config, message)
           : kind == "rnet" ? "check devices.rnet; " + BringUpCanHint(config.devices.rnet.interface)
                            : "check sim.world and sim.start");
    return b.Finish();
  }
  Devices& d = **opened;
  hw::DriveInterface& drive = *d.drive;
  const std::string name(drive.name());
  b.metrics()["name"] = name;
  b.metrics()["found"] = true;

  std::uint64_t neutral_sent = 0;
  std::uint64_t encoder_reports = 0;
  std::optional<hw::WheelTicks> first_ticks, last_ticks;
  bool ever_healthy = false;
  std::set<hw::DriveFault> faults_after_healthy;  // start-up faults before the first healthy
                                                  // status do not count: the link comes up
  const nav::Time start = clock.Now();
  const nav::Time end = start + nav::FromSeconds(seconds);
  nav::Time next_neutral = start;
  for (;;) {
    watch.Sample();
    const nav::Time now = clock.Now();
    if (now >= end) break;
    if (d.simulator) d.simulator->AdvanceTo(now);
    if (now >= next_neutral) {
      // SAFETY: the doctor only ever sends neutral (0, 0): it checks the link, it never moves
      // the chair. Nothing else in this file calls Send.
      drive.Send(hw::JoystickCommand{0, 0}, now);
      ++neutral_sent;
      next_neutral = now + kNeutralPeriod;
    }
    if (auto ticks = drive.PollTicks(now)) {
      ++encoder_reports;
      if (!first_ticks) first_ticks = ticks;
      last_ticks = ticks;
    }
    const hw::DriveStatus s = drive.status(now);
    const bool healthy = s.connected && s.faults.empty();
    if (ever_healthy) faults_after_healthy.insert(s.faults.begin(), s.faults.end());
    ever_healthy = ever_healthy || healthy;
    std::this_thread::sleep_for(kDrivePollPeriod);
  }
  const nav::Time now = clock.Now();
  const hw::DriveStatus status = drive.status(now);

  nlohmann::json& m = b.metrics();
  m["connected"] = status.connected;
  m["neutral_commands_sent"] = neutral_sent;
  m["commands_sent"] = status.commands_sent;
  m["link_errors"] = status.link_errors;
  m["encoder_reports"] = encoder_reports;
  nlohmann::json fault_names = nlohmann::json::array();
  for (hw::DriveFault f : status.faults) fault_names.push_back(hw::DriveFaultName(f));
  m["faults"] = fault_names;

  std::string where = name;
  if (kind == "serial") where += " on " + config.devices.serial.device;
  if (kind == "rnet") where += " on " + config.devices.rnet.interface;
  if (status.connected && status.faults.empty()) {
    b.Ok(where + ": connected, no faults");
  } else {
    std::set<hw::DriveFault> active(status.faults.begin(), status.faults.end());
    // A broken link first: it is usually why the far side is silent too.
    std::vector<hw::DriveFault> order;
    if (active.count(hw::DriveFault::kLinkError)) order.push_back(hw::DriveFault::kLinkError);
    for (hw::DriveFault f : active) {
      if (f != hw::DriveFault::kLinkError) order.push_back(f);
    }
    if (order.empty()) order.push_back(hw::DriveFault::kLinkError);  // not connected, no fault
    std::vector<std::string> hints;
    for (hw::DriveFault f : order) {
      if (std::string h = DriveFaultHint(config, f, status.detail); !h.empty()) hints.push_back(h);
    }
    b.Fail(where + ": " + (status.connected ? "connected" : "not connected") +
               (active.empty() ? "" : ", faults " + FaultNames(active)) +
               (status.detail.empty() ? "" : " (" + status.detail + ")"),
           hints.empty() ? "" : hints.front());
    for (std::size_t i = 1; i < hints.size(); ++i) b.Hint(hints[i]);
  }
  if (ever_healthy && status.faults.empty() && !faults_after_healthy.empty()) {
    b.Warn("faults during the check: " + FaultNames(faults_after_healthy) + " (cleared)",
           "an intermittent link: check connectors and cables for a loose contact");
  }
  b.Ok(std::to_string(neutral_sent) + " neutral commands sent (never motion)");

  // What the link itself counted.
  if (auto* serial = dynamic_cast<hw::serial::SerialDrive*>(&drive)) {
    const hw::serial::SerialDriveStats st = serial->stats();
    m["heartbeat_seen"] = st.board_status.has_value();
    m["board_frames_missed"] = st.board_frames_missed;
    m["checksum_errors"] = st.decoder.crc_errors;
    m["decoder_errors"] = st.decoder.errors();
    m["io_errors"] = st.io_errors;
    m["board_restarts"] = st.board_restarts;
    b.Ok(std::string(st.board_status ? "board heartbeat seen" : "no board heartbeat") + ", " +
         std::to_string(st.board_frames_missed) + " lost frames, " +
         std::to_string(st.decoder.crc_errors) + " checksum errors");
    if (st.board_status) {
      const hw::serial::BoardStatus& bs = *st.board_status;
      m["board_fault_code"] = bs.fault_code;
      m["board_rx_errors"] = bs.rx_errors;
      if (bs.fault_code != 0) {
        b.Ok(std::string("board fault ") + hw::serial::FaultCodeName(bs.fault_code));
      }
      if (bs.output_forward != 0 || bs.output_turn != 0) {
        b.Fail("the board applies forward " + std::to_string(bs.output_forward) + ", turn " +
                   std::to_string(bs.output_turn) + " although only neutral was sent",
               "STOP: the board drives without being asked to; switch the chair off and check "
               "the board's firmware and wiring before any use");
      }
    }
    if (st.board_frames_missed > 0 || st.decoder.errors() > 0) {
      b.Warn("damaged or lost frames on the serial line",
             "a noisy or marginal serial line: check the cable, its length and the ground, and "
             "that the baud rate matches the firmware's");
    }
  } else if (auto* rnet = dynamic_cast<hw::rnet::RnetDriveThread*>(&drive)) {
    const hw::rnet::RnetDriveStats st = rnet->stats();
    m["frames_from_other_nodes"] = st.frames_received;
    m["error_frames"] = st.error_frames;
    m["frames_dropped"] = st.frames_dropped;
    m["foreign_joystick_frames"] = st.foreign_joystick_frames;
    m["io_errors"] = st.io_errors;
    m["bus_off"] = Contains(status.detail, "bus-off");
    b.Ok(std::to_string(st.frames_received) + " frames from other nodes, " +
         std::to_string(st.error_frames) + " bus error frames" +
         (Contains(status.detail, "bus-off") ? ", bus-off" : ""));
  }

  // Encoders.
  const std::int64_t moved = first_ticks && last_ticks
                                 ? std::max(std::abs(last_ticks->left - first_ticks->left),
                                            std::abs(last_ticks->right - first_ticks->right))
                                 : 0;
  m["ticks_moved"] = moved;
  if (kind == "rnet") {
    b.Warn("no encoders on R-net: odometry needed from elsewhere",
           "with drive rnet the runtime has no wheel odometry and the safety gate stops every "
           "motion: wheel encoders on other hardware or visual odometry are needed "
           "(hw/README.md, No encoders)");
  } else if (encoder_reports == 0) {
    b.Fail("no encoder reports",
           kind == "serial" ? "the board sends no ENCODER frames: check its firmware and the "
                              "encoder wiring to its counters"
                            : "the drive reports no encoder counts");
  } else {
    b.Ok(std::to_string(encoder_reports) + " encoder reports");
    // 1% of a wheel turn is about a centimetre: more is motion, not encoder jitter.
    if (moved > config.chair.ticks_per_turn / 100) {
      b.Warn("wheels turned " + std::to_string(moved) + " ticks while only neutral was sent",
             "someone pushed the chair, or the controller moves it on its own: check the "
             "brakes and the controller before any use");
    } else {
      b.Ok("wheels still");
    }
  }
  return b.Finish();
}

// ---------------------------------------------------------------------------------------------
// storage

// Creates and removes a probe file in `dir`; the error text when that fails.
std::optional<std::string> ProbeWrite(const fs::path& dir) {
  const fs::path probe = dir / (".autochair-doctor-probe-" + std::to_string(::getpid()));
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) return std::string(std::strerror(errno));
  const char byte = 'x';
  const bool wrote = ::write(fd, &byte, 1) == 1;
  const int write_errno = errno;
  ::close(fd);
  ::unlink(probe.c_str());
  if (!wrote) return std::string(std::strerror(write_errno));
  return std::nullopt;
}

struct SqliteCloser {
  void operator()(sqlite3* db) const { sqlite3_close_v2(db); }
};
using SqliteHandle = std::unique_ptr<sqlite3, SqliteCloser>;

// The first column of each row of `sql`, as text, up to `max_rows` rows.
nav::Result<std::vector<std::string>> QueryColumn(sqlite3* db, const char* sql, int max_rows) {
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(db, sql, -1, &stmt, nullptr) != SQLITE_OK) {
    return nav::Status::Error("storage_error", sqlite3_errmsg(db));
  }
  std::vector<std::string> rows;
  int rc = SQLITE_ROW;
  while (static_cast<int>(rows.size()) < max_rows && (rc = sqlite3_step(stmt)) == SQLITE_ROW) {
    const unsigned char* text = sqlite3_column_text(stmt, 0);
    rows.emplace_back(text ? reinterpret_cast<const char*>(text) : "");
  }
  std::string error = (rc == SQLITE_ROW || rc == SQLITE_DONE) ? "" : sqlite3_errmsg(db);
  sqlite3_finalize(stmt);
  if (!error.empty()) return nav::Status::Error("storage_error", error);
  return rows;
}

nav::Result<long long> QueryInt(sqlite3* db, const char* sql) {
  auto rows = QueryColumn(db, sql, 1);
  if (!rows.ok()) return rows.status();
  if (rows->empty()) return nav::Status::Error("storage_error", "no result");
  try {
    return std::stoll(rows->front());
  } catch (const std::exception&) {
    return nav::Status::Error("storage_error", "not a number: " + rows->front());
  }
}

const char* kDamagedHint =
    "the database is damaged: stop autochaird, copy the data folder aside, then restore "
    "autochair.db from a backup (remove autochair.db-wal and autochair.db-shm with it), or move "
    "it away to start with an empty one; `sqlite3 autochair.db .recover` may save its contents";

// The database file, without changing it: maps::Database::Open would create a missing file and
// migrate an old schema, so it is opened read-only with SQLite directly.
void CheckDatabase(const fs::path& path, CheckBuilder& b) {
  nlohmann::json& m = b.metrics();
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) {
    m["database"] = "absent";
    b.Ok("no database yet (autochair.db is created at the first start)");
    return;
  }
  if (!fs::is_regular_file(st)) {
    m["database"] = "not a file";
    b.Fail(path.string() + " is not a file", "move it away: autochaird keeps its database there");
    return;
  }
  m["database_bytes"] = static_cast<double>(fs::file_size(path, ec));
  if (::access(path.c_str(), R_OK | W_OK) != 0) {
    b.Fail("autochair.db is not writable: " + std::string(std::strerror(errno)),
           "give the user autochaird runs as read and write access to " + path.string() +
               " (`sudo chown USER " + path.string() + "`)");
  }
  sqlite3* raw = nullptr;
  const int rc = sqlite3_open_v2(path.c_str(), &raw, SQLITE_OPEN_READONLY, nullptr);
  SqliteHandle db(raw);
  if (rc != SQLITE_OK) {
    m["database"] = "unreadable";
    b.Fail("autochair.db cannot be opened: " + std::string(raw ? sqlite3_errmsg(raw) : "no memory"),
           kDamagedHint);
    return;
  }
  sqlite3_busy_timeout(db.get(), 2000);  // a running autochaird may be writing
  auto app_id = QueryInt(db.get(), "PRAGMA application_id");
  auto tables = QueryInt(db.get(), "SELECT count(*) FROM sqlite_schema");
  auto version = QueryInt(db.get(), "PRAGMA user_version");
  if (!app_id.ok() || !tables.ok() || !version.ok()) {
    const nav::Status& s = !app_id.ok()   ? app_id.status()
                           : !tables.ok() ? tables.status()
                                          : version.status();
    m["database"] = "unreadable";
    // SQLITE_CANTOPEN: permissions (or a WAL file that cannot be made), not damage.
    b.Fail("autochair.db cannot be read: " + s.message(),
           Contains(s.message(), "unable to open")
               ? "check that the user autochaird runs as may read and write " + path.string() +
                     ", its -wal and -shm files and the folder"
               : kDamagedHint);
    return;
  }
  if (*app_id != maps::kApplicationId && (*app_id != 0 || *tables != 0)) {
    m["database"] = "foreign";
    b.Fail("autochair.db is not an autochair database (application_id " + std::to_string(*app_id) +
               ")",
           "another program's file has autochair's name: move it away");
    return;
  }
  const auto& migrations = maps::BundledMigrations();
  const int latest = migrations.empty() ? 0 : migrations.back().version;
  m["schema_version"] = *version;
  m["schema_version_current"] = latest;
  const std::string schema = "autochair.db schema " + std::to_string(*version);
  if (*version > latest) {
    b.Fail(schema + ", newer than this autochaird (" + std::to_string(latest) + ")",
           "a newer autochaird wrote it: install that version again, or restore a backup made "
           "for this one");
  } else if (*version < latest) {
    b.Warn(schema + " (this autochaird migrates it to " + std::to_string(latest) +
               " at its next start)",
           "back up the data folder before starting the new version");
  } else {
    b.Ok(schema + " (current)");
  }

  auto integrity = QueryColumn(db.get(), "PRAGMA integrity_check", 5);
  if (!integrity.ok()) {
    m["integrity"] = "error";
    b.Fail("integrity check failed: " + integrity.status().message(), kDamagedHint);
    return;
  }
  if (integrity->size() == 1 && integrity->front() == "ok") {
    m["integrity"] = "ok";
    b.Ok("integrity ok");
  } else {
    m["integrity"] = "damaged";
    std::string problems;
    for (const std::string& p : *integrity) problems += (problems.empty() ? "" : "; ") + p;
    b.Fail("integrity check: " + problems, kDamagedHint);
  }
  if (*version >= 2) {
    if (auto maps_count = QueryInt(db.get(), "SELECT count(*) FROM maps"); maps_count.ok()) {
      m["maps"] = *maps_count;
      b.Ok(std::to_string(*maps_count) + (*maps_count == 1 ? " map" : " maps"));
    }
  }
}

}  // namespace

DoctorCheck CheckStorage(const std::string& data_dir) {
  CheckBuilder b("storage");
  std::error_code ec;
  fs::path dir = fs::absolute(data_dir.empty() ? fs::path(".") : fs::path(data_dir), ec);
  if (ec) dir = data_dir;
  dir = dir.lexically_normal();
  b.metrics()["data_dir"] = dir.string();

  // The folder itself, or the nearest folder above it that exists.
  fs::path existing = dir;
  const fs::file_status st = fs::status(dir, ec);
  const bool exists = fs::exists(st);
  if (exists && !fs::is_directory(st)) {
    b.Fail(dir.string() + " exists but is not a folder",
           "server.data_dir (or --data-dir) must name a folder: move the file away or choose "
           "another folder");
    return b.Finish();
  }
  if (exists) {
    if (auto error = ProbeWrite(dir)) {
      b.metrics()["writable"] = false;
      b.Fail(dir.string() + " is not writable: " + *error,
             "give the user autochaird runs as write access (`sudo chown -R USER " + dir.string() +
                 "`), and check the file system is not mounted read-only (`findmnt -T " +
                 dir.string() + "`)");
    } else {
      b.metrics()["writable"] = true;
      b.Ok(dir.string() + " writable");
    }
  } else {
    while (existing.has_relative_path() && !fs::exists(fs::status(existing, ec))) {
      existing = existing.parent_path();
    }
    const fs::file_status above = fs::status(existing, ec);
    std::optional<std::string> error;
    if (!fs::is_directory(above)) {
      error = existing.string() + " is not a folder";
    } else if (auto probe = ProbeWrite(existing)) {
      error = existing.string() + " is not writable: " + *probe;
    }
    b.metrics()["writable"] = !error.has_value();
    if (error) {
      b.Fail(dir.string() + " does not exist and cannot be created (" + *error + ")",
             "create it with write access for the user autochaird runs as (`sudo install -d -o "
             "USER " +
                 dir.string() + "`), or set server.data_dir (--data-dir) to a writable folder");
      return b.Finish();
    }
    b.Warn(dir.string() + " does not exist yet",
           "autochaird creates it at its start; create it now with `mkdir -p " + dir.string() +
               "` if another user will run autochaird");
  }

  // Free space on its file system.
  struct statvfs vfs {};
  if (::statvfs((exists ? dir : existing).c_str(), &vfs) == 0) {
    const double free_bytes = static_cast<double>(vfs.f_bavail) * static_cast<double>(vfs.f_frsize);
    b.metrics()["free_bytes"] = free_bytes;
    const std::string text = Bytes(free_bytes) + " free";
    const std::string hint =
        "free disk space on that file system: recordings (--record folders) and old logs are "
        "the big users (`du -sh " +
        dir.string() + "/*`)";
    if (free_bytes < kFailFreeBytes) {
      b.Fail(text, hint);
    } else if (free_bytes < kWarnFreeBytes) {
      b.Warn(text, hint);
    } else {
      b.Ok(text);
    }
  } else {
    b.Warn("free space unknown: " + std::string(std::strerror(errno)), "");
  }

  if (exists) CheckDatabase(dir / "autochair.db", b);
  return b.Finish();
}

namespace {

// ---------------------------------------------------------------------------------------------
// clock

struct RunClocks {
  std::chrono::system_clock::time_point system_start, system_end;
  std::chrono::steady_clock::time_point steady_start, steady_end;
};

DoctorCheck CheckClock(const SteadyWatch& watch, const RunClocks& run) {
  CheckBuilder b("clock");
  nlohmann::json& m = b.metrics();
  const std::time_t now = std::chrono::system_clock::to_time_t(run.system_end);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S UTC", &utc);
  const int year = utc.tm_year + 1900;
  m["system_time"] = text;
  m["year"] = year;
  if (year < kMinYear) {
    b.Fail(std::string("system time ") + text + " is not plausible",
           "set the date (`sudo timedatectl set-time 'YYYY-MM-DD HH:MM:SS'`) and enable NTP "
           "(`sudo timedatectl set-ntp true`); a computer without a clock battery forgets it");
  } else {
    b.Ok(std::string("system time ") + text);
  }

  const double steady_s = std::chrono::duration<double>(run.steady_end - run.steady_start).count();
  const double system_s = std::chrono::duration<double>(run.system_end - run.system_start).count();
  m["steady_samples"] = watch.samples;
  m["steady_backwards"] = watch.backwards;
  m["system_minus_steady_s"] = system_s - steady_s;
  if (watch.backwards > 0 || steady_s < 0) {
    b.Fail("steady clock went backwards " + std::to_string(watch.backwards) + " times (by up to " +
               Fixed(1000.0 * watch.worst_backwards_s, 3) + " ms)",
           "the kernel's clock source is broken (a VM or an unstable TSC): check `cat "
           "/sys/devices/system/clocksource/clocksource0/current_clocksource`; the control "
           "loop's timing depends on it");
  } else {
    b.Ok("steady clock monotonic (" + std::to_string(watch.samples) + " readings over " +
         Fixed(steady_s, 1) + " s)");
  }
  if (std::abs(system_s - steady_s) > 1.0) {
    b.Warn("system clock stepped by " + Fixed(system_s - steady_s, 1) + " s during the check",
           "something set the date while the check ran (NTP correcting a wrong date?): run the "
           "check again once the date is right");
  }

  // The kernel's view of time synchronisation (set by chrony, ntpd or systemd-timesyncd):
  // modes 0 reads without changing anything.
  timex tx{};
  tx.modes = 0;
  const int state = ::adjtimex(&tx);
  const std::string ntp_hint =
      "enable time synchronisation: `sudo timedatectl set-ntp true` (systemd-timesyncd or "
      "chrony), with network access to an NTP server";
  if (state < 0) {
    m["ntp_synchronised"] = nullptr;
    b.Warn("NTP state unknown: " + std::string(std::strerror(errno)), ntp_hint);
  } else {
    const bool synced = state != TIME_ERROR && (tx.status & STA_UNSYNC) == 0;
    m["ntp_synchronised"] = synced;
    m["ntp_max_error_ms"] = static_cast<double>(tx.maxerror) / 1000.0;
    m["ntp_estimated_error_ms"] = static_cast<double>(tx.esterror) / 1000.0;
    if (synced) {
      b.Ok("NTP synchronised (estimated error " + Fixed(tx.esterror / 1000.0, 1) + " ms)");
    } else {
      b.Warn("not NTP-synchronised", ntp_hint);
    }
  }
  return b.Finish();
}

}  // namespace

const char* CheckStatusName(CheckStatus status) {
  switch (status) {
    case CheckStatus::kOk:
      return "ok";
    case CheckStatus::kWarn:
      return "warn";
    case CheckStatus::kFail:
      return "fail";
  }
  return "fail";
}

bool DoctorReport::ok() const {
  return std::none_of(checks.begin(), checks.end(),
                      [](const DoctorCheck& c) { return c.status == CheckStatus::kFail; });
}

DoctorReport RunDoctor(const DoctorOptions& options) {
  RunClocks run;
  run.system_start = std::chrono::system_clock::now();
  run.steady_start = std::chrono::steady_clock::now();
  SteadyWatch watch;
  watch.Sample();

  DoctorReport report;
  nlohmann::json overrides = nlohmann::json::object();
  if (!options.data_dir.empty()) overrides["server"]["data_dir"] = options.data_dir;
  const nav::Result<Config> config = LoadConfig(options.config_path, overrides);
  report.checks.push_back(CheckConfig(options.config_path, config));

  DoctorCheck camera, drive, storage;
  if (config.ok()) {
    // The camera and the drive are polled at the same time, each on a thread of its own.
    SteadyWatch camera_watch, drive_watch;
    std::thread camera_thread([&] {
      camera =
          Guarded("camera", [&] { return CheckCamera(*config, options.seconds, camera_watch); });
    });
    std::thread drive_thread([&] {
      drive = Guarded("drive", [&] { return CheckDrive(*config, options.seconds, drive_watch); });
    });
    storage = Guarded("storage", [&] { return CheckStorage(config->server.data_dir); });
    camera_thread.join();
    drive_thread.join();
    watch.Merge(camera_watch);
    watch.Merge(drive_watch);
  } else {
    camera = NotChecked("camera");
    drive = NotChecked("drive");
    storage = options.data_dir.empty()
                  ? NotChecked("storage")
                  : Guarded("storage", [&] { return CheckStorage(options.data_dir); });
  }
  // The clock is watched for the whole run, however quickly the devices failed.
  const auto watch_end = run.steady_start + std::chrono::duration_cast<std::chrono::nanoseconds>(
                                                std::chrono::duration<double>(options.seconds));
  do {
    watch.Sample();
    std::this_thread::sleep_for(milliseconds(1));
  } while (std::chrono::steady_clock::now() < watch_end);
  run.system_end = std::chrono::system_clock::now();
  run.steady_end = std::chrono::steady_clock::now();
  report.checks.push_back(std::move(camera));
  report.checks.push_back(std::move(drive));
  report.checks.push_back(std::move(storage));
  report.checks.push_back(Guarded("clock", [&] { return CheckClock(watch, run); }));
  return report;
}

void PrintDoctorReport(const DoctorReport& report, std::ostream& out) {
  int counts[3] = {0, 0, 0};
  for (const DoctorCheck& c : report.checks) {
    ++counts[static_cast<int>(c.status)];
    out << std::left << std::setw(4) << CheckStatusName(c.status) << "  " << std::setw(7) << c.name
        << "  " << c.detail << "\n";
    if (c.status == CheckStatus::kOk) continue;
    for (const std::string& h : c.hints) out << "      hint: " << h << "\n";
  }
  out << std::right << "summary: " << counts[0] << " ok, " << counts[1] << " warn, " << counts[2]
      << " fail" << (report.ok() ? "" : ": not ready to drive") << "\n";
}

nlohmann::json DoctorReportToJson(const DoctorReport& report) {
  nlohmann::json checks = nlohmann::json::array();
  for (const DoctorCheck& c : report.checks) {
    std::string hint;
    for (const std::string& h : c.hints) hint += (hint.empty() ? "" : "; ") + h;
    checks.push_back({{"name", c.name},
                      {"status", CheckStatusName(c.status)},
                      {"detail", c.detail},
                      {"hint", hint},
                      {"metrics", c.metrics}});
  }
  return {{"checks", checks}, {"ok", report.ok()}};
}

int DoctorCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  po::options_description options("Options");
  options.add_options()                                                                        //
      ("help,h", "show this help")                                                             //
      ("config", po::value<std::string>(), "config file (JSON); default: built-in")            //
      ("data-dir", po::value<std::string>(), "data folder (default: the config's)")            //
      ("seconds", po::value<double>()->default_value(3.0), "how long to poll the devices, s")  //
      ("json", "print one JSON object instead of the table");
  po::variables_map vm;
  try {
    const auto first = args.empty() ? args.end() : args.begin() + 1;  // past "doctor"
    // No positional arguments: a stray word is an error, not silently ignored.
    const po::positional_options_description none;
    po::store(po::command_line_parser(std::vector<std::string>(first, args.end()))
                  .options(options)
                  .positional(none)
                  .run(),
              vm);
    po::notify(vm);
  } catch (const po::error& e) {
    return Fail(err, std::string(e.what()) + " (see doctor --help)", 2);
  }
  if (vm.count("help")) {
    out << kUsage << options;
    return 0;
  }
  DoctorOptions doctor;
  doctor.seconds = vm["seconds"].as<double>();
  if (!(doctor.seconds >= 0.1 && doctor.seconds <= 600.0)) {
    return Fail(err, "--seconds must be between 0.1 and 600, got " + Fixed(doctor.seconds, 3), 2);
  }
  if (vm.count("config")) doctor.config_path = vm["config"].as<std::string>();
  if (vm.count("data-dir")) doctor.data_dir = vm["data-dir"].as<std::string>();
  const bool json = vm.count("json") > 0;

  // The report says what the drivers would log (a camera retrying every 2 s, a bus down).
  nav::SetMinLogLevel(nav::LogLevel::kError);
  if (!json) {
    out << "autochaird doctor: polling the camera and the drive for " << Fixed(doctor.seconds, 1)
        << " s (the drive is sent neutral commands only: the chair does not move)\n"
        << std::flush;
  }
  const DoctorReport report = RunDoctor(doctor);
  if (json) {
    out << DoctorReportToJson(report).dump(2) << "\n";
  } else {
    PrintDoctorReport(report, out);
  }
  return report.ok() ? 0 : 1;
}

}  // namespace autochair::server
