#pragma once

#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace autochair::server {

// `autochaird doctor [--config F] [--data-dir D] [--seconds S] [--json]`: checks an
// installation the way a technician would by hand, and says what to do about each problem:
//   config   the config file (or the built-in default) loads and validates;
//   camera   the configured camera opens (OpenDevices) and delivers frames for S seconds on the
//            wall clock: frame rate against the configured one, frame size against
//            sim.camera.intrinsics (what perception is built with), valid depth pixels,
//            increasing timestamps;
//   drive    the configured drive opens and, for the same S seconds, gets NEUTRAL commands only
//            (never motion) while its status and encoder counts are read: board or bus found,
//            faults, link errors, heartbeats, encoder reports (none on R-net: a warning);
//   storage  the data folder exists and is writable, free disk space, and the database opens
//            read-only with PRAGMA integrity_check ok and a schema version this binary knows;
//   clock    the system date is plausible, the steady clock never went backwards during the run,
//            and the kernel's NTP state (adjtimex) says synchronised (a warning otherwise).
// The camera and the drive are opened separately (the other device of each run is the
// simulated one), so a missing drive never hides the state of the camera and vice versa. Run it
// with autochaird stopped: the serial port is opened exclusively and a USB camera by one
// process at a time. `args` starts with "doctor". Prints one line per check and a summary (or,
// with --json, one JSON object); exit codes: 0 no check failed (warnings allowed), 1 a check
// failed, 2 bad command line.
int DoctorCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

enum class CheckStatus { kOk = 0, kWarn = 1, kFail = 2 };
// "ok", "warn", "fail".
const char* CheckStatusName(CheckStatus status);

// The outcome of one check.
struct DoctorCheck {
  std::string name;                       // "config", "camera", "drive", "storage", "clock"
  CheckStatus status = CheckStatus::kOk;  // the worst of its findings
  std::string detail;                     // one line: what was found
  std::vector<std::string> hints;         // what to do about each warning or failure
  nlohmann::json metrics = nlohmann::json::object();  // the numbers behind the detail
};

struct DoctorOptions {
  std::string config_path;  // empty: the built-in default config
  std::string data_dir;     // empty: the config's server.data_dir
  double seconds = 3.0;     // how long the camera and the drive are polled, s (wall clock)
};

struct DoctorReport {
  std::vector<DoctorCheck> checks;  // config, camera, drive, storage, clock, in that order
  bool ok() const;                  // no check failed (warnings allowed)
};

// Runs every check; the camera and the drive are polled at the same time, so it takes about
// options.seconds. Never throws; a device or a file that misbehaves is a failed check.
DoctorReport RunDoctor(const DoctorOptions& options);

// One line per check ("ok    camera   ..."), "hint: ..." lines under each one that is not ok,
// then a summary line.
void PrintDoctorReport(const DoctorReport& report, std::ostream& out);
// {"checks": [{"name", "status", "detail", "hint", "metrics": {...}}], "ok": bool}; "hint" joins
// the check's hints with "; " (empty when none).
nlohmann::json DoctorReportToJson(const DoctorReport& report);

// The storage check alone: the folder `data_dir` (relative to the working directory) and the
// database autochair.db in it. Changes nothing but a probe file it removes at once: a missing
// folder or database is not created, an old schema is not migrated.
DoctorCheck CheckStorage(const std::string& data_dir);

}  // namespace autochair::server
