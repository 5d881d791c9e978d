#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "nav/core/camera_model.h"
#include "nav/core/status.h"
#include "nav/perception/mount_calibration.h"

namespace autochair::server {

// `autochaird calibrate-camera [--config F] [--world W] [--seed N] [--frames N] [--options F]
// [--write]`: takes N frames from the configured camera (the simulated chair standing at its
// start by default), estimates the camera's height, pitch and roll from the floor and its yaw
// from a wall faced squarely (nav/perception/mount_calibration.h), prints them with their
// uncertainty, and with --write stores them as sim.camera.mount in the --config file. `args`
// starts with "calibrate-camera". Exit codes as autochaird's: 0 ok, 1 the calibration or the
// write failed, 2 bad command line or config.
int CalibrateCameraCommand(const std::vector<std::string>& args, std::ostream& out,
                           std::ostream& err);

// Calibration options from JSON text (an object of MountCalibrationOptions' keys): absent keys
// keep their defaults; unknown keys, wrong types and values out of range are "invalid_config"
// errors naming `source` and the key.
nav::Result<nav::perception::MountCalibrationOptions> ParseMountCalibrationOptions(
    const std::string& text, const std::string& source);

// Writes the mount's z, pitch_deg and roll_deg (and yaw_deg when `with_yaw`) into
// sim.camera.mount of the JSON config file at `path`, keeping every other key and the keys'
// order. The new text must parse as a valid config; it goes to a temporary file beside the
// config that then replaces it (rename), so a crash leaves the old file or the new one, never a
// mix. Errors ("invalid_config", "write_failed") name the file.
nav::Status WriteCameraMount(const std::string& path, const nav::CameraMount& mount, bool with_yaw);

}  // namespace autochair::server
