#include "server/app/calibrate_camera.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <boost/program_options.hpp>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include "nav/core/time.h"
#include "server/config/config.h"
#include "server/config/options_json.h"
#include "server/runtime/devices.h"

namespace autochair::server {
namespace {

namespace po = boost::program_options;
using nav::perception::MountCalibration;
using nav::perception::MountCalibrationOptions;
using nav::perception::MountValue;

constexpr const char* kUsage =
    R"(autochaird calibrate-camera: measures the camera mount from the floor (and a wall).

Stand the chair on level floor with a clear patch of floor in front of the camera (about 3 m by
2 m, no rugs or furniture) and, for the yaw, square to a plain wall 2-4 m ahead. The command
takes --frames frames from the configured camera, fits the floor plane (height, pitch, roll) and
the wall plane (yaw), and prints each with its 1-sigma uncertainty. With --write it stores them
as sim.camera.mount in the --config file (x and y stay as configured).

Usage:
  autochaird calibrate-camera [--config F] [--world W] [--seed N] [--frames N] [--options F]
                              [--write]

)";

int Fail(std::ostream& err, const std::string& message, int code) {
  err << "autochaird: calibrate-camera: " << message << "\n";
  return code;
}

std::string Fixed(double value, int decimals) {
  if (std::abs(value) < 0.5 * std::pow(10.0, -decimals)) value = 0.0;  // no "-0.00"
  std::ostringstream s;
  s << std::fixed << std::setprecision(decimals) << value;
  return s.str();
}

nav::Result<std::string> ReadText(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return nav::Status::Error("invalid_config", std::string("cannot read ") + what + " '" + path +
                                                    "': " + std::strerror(errno));
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Up to `count` frames from the configured camera, the chair standing still: the simulated
// chair renders one per camera period, a recording plays back at its own pace.
nav::Result<std::vector<nav::RgbdFrame>> TakeFrames(const Config& config, int count,
                                                    std::string& camera_name) {
  const nav::Time start{};
  auto devices = OpenDevices(config, start);
  if (!devices.ok()) return devices.status();
  Devices& d = **devices;
  camera_name = std::string(d.camera->name());
  const double period_s = 1.0 / config.sim.camera_hz;
  std::vector<nav::RgbdFrame> frames;
  // A camera that delivers nothing for 20 periods per frame wanted is not delivering.
  const long polls = 20L * count + 20;
  for (long i = 1; i <= polls && static_cast<int>(frames.size()) < count; ++i) {
    const nav::Time now = nav::TimeFromSeconds(static_cast<double>(i) * period_s);
    if (d.simulator) d.simulator->AdvanceTo(now);
    if (auto frame = d.camera->Poll(now)) frames.push_back(std::move(*frame));
  }
  if (static_cast<int>(frames.size()) < count) {
    const hw::CameraStatus status = d.camera->status();
    return nav::Status::Error("camera_failed",
                              camera_name + " delivered " + std::to_string(frames.size()) + " of " +
                                  std::to_string(count) + " frames" +
                                  (status.detail.empty() ? "" : ": " + status.detail));
  }
  return frames;
}

// One line: the value as --write stores it, its uncertainty and spread in `error_unit` (mm
// for the height: a tenth of a millimetre is not "0.0000 m").
void PrintValue(std::ostream& out, const char* name, const MountValue& v, const char* unit,
                int decimals, double nominal, double error_scale, const char* error_unit,
                int error_decimals) {
  out << "  " << std::left << std::setw(7) << name << std::right << std::setw(9)
      << Fixed(v.value, decimals) << " " << std::left << std::setw(4) << unit << std::right
      << "+/- " << Fixed(error_scale * v.sigma, error_decimals) << " " << error_unit
      << "  (spread over frames " << Fixed(error_scale * v.spread, error_decimals) << " "
      << error_unit << "; nominal " << Fixed(nominal, decimals) << " " << unit << ")\n";
}

void PrintCalibration(std::ostream& out, const MountCalibration& c, const nav::CameraMount& nominal,
                      const std::string& camera) {
  out << "camera mount from " << c.per_frame.size() << " of " << c.frames << " frames (" << camera
      << "):\n";
  PrintValue(out, "height", c.height, "m", 4, nominal.z, 1000.0, "mm", 2);
  PrintValue(out, "pitch", c.pitch_deg, "deg", 3, nominal.pitch_deg, 1.0, "deg", 3);
  PrintValue(out, "roll", c.roll_deg, "deg", 3, nominal.roll_deg, 1.0, "deg", 3);
  if (c.has_yaw) {
    PrintValue(out, "yaw", c.yaw_deg, "deg", 3, nominal.yaw_deg, 1.0, "deg", 3);
  } else {
    out << "  yaw     unavailable: " << c.yaw_problem << " (kept at " << Fixed(nominal.yaw_deg, 2)
        << " deg)\n";
  }
  out << "  floor: " << c.floor_inliers << " points per frame, RMS residual "
      << Fixed(1000.0 * c.floor_rms_residual, 1) << " mm\n";
  if (c.has_yaw) {
    out << "  wall:  " << c.wall_inliers << " points per frame, RMS residual "
        << Fixed(1000.0 * c.wall_rms_residual, 1) << " mm\n";
  }
  for (const std::string& r : c.rejected) out << "  rejected " << r << "\n";
}

// Rounds to what the camera can tell apart (0.1 mm, 0.001 degrees) and to what the printout
// shows: `scale` is 1e4 or 1e3, and dividing by it gives the shortest double ("1.15", not
// "1.1500000000000001").
double Round(double value, double scale) { return std::round(value * scale) / scale; }

// Writes `text` to `path` through a temporary file in the same folder and a rename.
nav::Status ReplaceFile(const std::filesystem::path& path, const std::string& text) {
  // Hidden, beside the config (a rename does not cross file systems), one per process.
  std::string tmp_name = ".";
  tmp_name += path.filename().string();
  tmp_name += ".tmp-";
  tmp_name += std::to_string(getpid());
  const std::filesystem::path tmp = path.parent_path() / tmp_name;
  // errno first: building the message may allocate.
  auto fail = [&](const char* what) {
    const std::string reason = std::strerror(errno);
    ::unlink(tmp.c_str());
    return nav::Status::Error("write_failed", "cannot write config '" + path.string() + "': " +
                                                  what + " " + tmp.string() + ": " + reason);
  };

  struct stat st {};
  const mode_t mode = ::stat(path.c_str(), &st) == 0 ? (st.st_mode & 07777) : 0644;
  ::unlink(tmp.c_str());  // left by a crashed run that had this process id
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, mode);
  if (fd < 0) return fail("creating");
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int error = errno;
      ::close(fd);
      errno = error;
      return fail("writing");
    }
    done += static_cast<std::size_t>(n);
  }
  // The new bytes reach the disk before the name points at them.
  if (::fsync(fd) != 0) {
    const int error = errno;
    ::close(fd);
    errno = error;
    return fail("syncing");
  }
  if (::close(fd) != 0) return fail("closing");
  if (::rename(tmp.c_str(), path.c_str()) != 0) return fail("renaming");
  const std::filesystem::path dir = path.parent_path().empty() ? "." : path.parent_path();
  if (const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); dfd >= 0) {
    ::fsync(dfd);  // the rename itself; best effort: some file systems refuse it
    ::close(dfd);
  }
  return nav::Status::Ok();
}

}  // namespace

nav::Result<MountCalibrationOptions> ParseMountCalibrationOptions(const std::string& text,
                                                                  const std::string& source) {
  MountCalibrationOptions options;
  if (nav::Status s = ParseOptions(text, source, options); !s.ok()) return s;
  return options;
}

nav::Status WriteCameraMount(const std::string& path, const nav::CameraMount& mount,
                             bool with_yaw) {
  // A symlinked config is updated where it lives; the link stays.
  std::error_code ec;
  std::filesystem::path target = path;
  if (std::filesystem::is_symlink(target, ec)) {
    target = std::filesystem::canonical(target, ec);
    if (ec) {
      return nav::Status::Error("write_failed",
                                "cannot resolve config '" + path + "': " + ec.message());
    }
  }
  auto text = ReadText(target.string(), "config");
  if (!text.ok()) return text.status();
  // ordered_json: the file keeps its keys in the order the technician wrote them.
  nlohmann::ordered_json json = nlohmann::ordered_json::parse(*text, nullptr, false);
  if (json.is_discarded()) {
    return nav::Status::Error("invalid_config", path + ": not valid JSON");
  }
  if (!json.is_object()) return nav::Status::Error("invalid_config", path + ": expected an object");
  nlohmann::ordered_json* node = &json;
  std::string where;
  for (const char* key : {"sim", "camera", "mount"}) {
    if (!where.empty()) where += '.';
    where += key;
    if (!node->contains(key)) (*node)[key] = nlohmann::ordered_json::object();
    node = &(*node)[key];
    if (!node->is_object()) {
      return nav::Status::Error("invalid_config", path + ": " + where + ": expected an object");
    }
  }
  (*node)["z"] = Round(mount.z, 1e4);
  (*node)["pitch_deg"] = Round(mount.pitch_deg, 1e3);
  (*node)["roll_deg"] = Round(mount.roll_deg, 1e3);
  if (with_yaw) (*node)["yaw_deg"] = Round(mount.yaw_deg, 1e3);
  const std::string out = json.dump(2) + "\n";
  // Never write a config the server would refuse.
  if (auto check = ParseConfig(out, path); !check.ok()) {
    return nav::Status::Error(
        "invalid_config", "the calibrated config would not be valid: " + check.status().message());
  }
  return ReplaceFile(target, out);
}

int CalibrateCameraCommand(const std::vector<std::string>& args, std::ostream& out,
                           std::ostream& err) {
  po::options_description options("Options");
  options.add_options()                                                                //
      ("help,h", "show this help")                                                     //
      ("config", po::value<std::string>(), "config file (JSON); default: built-in")    //
      ("world", po::value<std::string>(), "simulated world: bundled name or file")     //
      ("seed", po::value<int>(), "simulator random seed")                              //
      ("frames", po::value<int>()->default_value(10), "frames to average (1-1000)")    //
      ("options", po::value<std::string>(), "calibration options file (JSON object)")  //
      ("write", "store the measured mount as sim.camera.mount in the --config file");
  po::variables_map vm;
  try {
    const auto first = args.empty() ? args.end() : args.begin() + 1;  // past "calibrate-camera"
    po::store(
        po::command_line_parser(std::vector<std::string>(first, args.end())).options(options).run(),
        vm);
    po::notify(vm);
  } catch (const po::error& e) {
    return Fail(err, std::string(e.what()) + " (see calibrate-camera --help)", 2);
  }
  if (vm.count("help")) {
    out << kUsage << options;
    return 0;
  }
  const int frame_count = vm["frames"].as<int>();
  if (frame_count < 1 || frame_count > 1000) {
    return Fail(err, "--frames must be between 1 and 1000, got " + std::to_string(frame_count), 2);
  }
  const std::string config_path = vm.count("config") ? vm["config"].as<std::string>() : "";
  const bool write = vm.count("write") > 0;
  // Refused before any frame is taken: there is nowhere to write.
  if (write && config_path.empty()) {
    return Fail(err,
                "--write needs --config FILE: the built-in config has no file to store the mount "
                "in",
                2);
  }
  nlohmann::json overrides = nlohmann::json::object();
  if (vm.count("world")) overrides["sim"]["world"] = vm["world"].as<std::string>();
  if (vm.count("seed")) overrides["sim"]["seed"] = vm["seed"].as<int>();
  auto config = LoadConfig(config_path, overrides);
  if (!config.ok()) return Fail(err, config.status().message(), 2);
  MountCalibrationOptions calibration;
  if (vm.count("options")) {
    const std::string path = vm["options"].as<std::string>();
    auto text = ReadText(path, "calibration options");
    if (!text.ok()) return Fail(err, text.status().message(), 2);
    auto parsed = ParseMountCalibrationOptions(*text, path);
    if (!parsed.ok()) return Fail(err, parsed.status().message(), 2);
    calibration = *parsed;
  }

  std::string camera_name;
  auto frames = TakeFrames(*config, frame_count, camera_name);
  if (!frames.ok()) return Fail(err, frames.status().message(), 1);
  const nav::CameraMount& nominal = config->sim.camera.mount;
  auto result =
      nav::perception::CalibrateMount(*frames, config->sim.camera.intrinsics, nominal, calibration);
  if (!result.ok()) return Fail(err, result.status().ToString(), 1);
  PrintCalibration(out, *result, nominal, camera_name);

  if (!write) {
    out << "not written (add --write to store it in the --config file)\n";
    return 0;
  }
  if (nav::Status s = WriteCameraMount(config_path, result->mount, result->has_yaw); !s.ok()) {
    return Fail(err, s.message(), 1);
  }
  out << "wrote sim.camera.mount (z, pitch_deg, roll_deg" << (result->has_yaw ? ", yaw_deg" : "")
      << ") to " << config_path << "\n";
  return 0;
}

}  // namespace autochair::server
