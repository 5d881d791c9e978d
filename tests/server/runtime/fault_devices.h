#pragma once

// Fault injectors for scenario tests: wrappers around a device that pass it through until told
// to fail in one of the ways real devices fail.

#include <algorithm>
#include <deque>
#include <memory>
#include <optional>
#include <string>

#include "hw/camera_interface.h"
#include "hw/drive_interface.h"

namespace autochair::server::testing {

// A camera that stops, freezes or lags. The wrapped camera is polled every time, so the world
// keeps its timing whatever is delivered.
class FaultyCamera final : public hw::CameraInterface {
 public:
  enum class Fault {
    kNone,
    kStopped,         // nothing is delivered (a driver that stalls quietly)
    kFrozenStamp,     // the last frame again, stamp and all, every time one is due
    kFrozenNewStamp,  // the last image again with the new frame's stamp and sequence
    kLate,            // every frame delivered late_s after its capture, stamp unchanged
  };

  explicit FaultyCamera(std::unique_ptr<hw::CameraInterface> inner) : inner_(std::move(inner)) {}
  std::string_view name() const override { return "faulty-camera"; }
  hw::CameraStatus status() const override { return inner_->status(); }

  void SetFault(Fault fault, double late_s = 0.5) {
    fault_ = fault;
    late_s_ = late_s;
    if (fault == Fault::kNone) late_.clear();
  }

  std::optional<nav::RgbdFrame> Poll(nav::Time now) override {
    std::optional<nav::RgbdFrame> frame = inner_->Poll(now);
    switch (fault_) {
      case Fault::kNone:
        if (frame) last_ = *frame;
        return frame;
      case Fault::kStopped:
        return std::nullopt;
      case Fault::kFrozenStamp:
        if (!frame || !last_) return std::nullopt;
        return last_;
      case Fault::kFrozenNewStamp: {
        if (!frame || !last_) return std::nullopt;
        nav::RgbdFrame copy = *last_;
        copy.stamp = frame->stamp;
        copy.sequence = frame->sequence;
        return copy;
      }
      case Fault::kLate: {
        if (frame) late_.push_back(std::move(*frame));
        std::optional<nav::RgbdFrame> out;
        while (!late_.empty() && nav::ToSeconds(now - late_.front().stamp) >= late_s_ - 1e-9) {
          out = std::move(late_.front());
          late_.pop_front();
        }
        return out;
      }
    }
    return std::nullopt;
  }

 private:
  std::unique_ptr<hw::CameraInterface> inner_;
  Fault fault_ = Fault::kNone;
  double late_s_ = 0.5;
  std::optional<nav::RgbdFrame> last_;
  std::deque<nav::RgbdFrame> late_;
};

// A drive whose encoders freeze or jump, or whose board goes silent or reports a fault, as the
// serial drive reports these (hw/serial/serial_drive.h): silence is kBoardSilent once no frame
// came for the board timeout (and no ticks meanwhile), a board fault is kBoardFault.
class FaultyDrive final : public hw::DriveInterface {
 public:
  enum class Fault { kNone, kEncodersFrozen, kEncoderJump, kBoardSilent, kBoardFault };
  static constexpr double kBoardTimeoutS = 0.3;  // SerialDriveOptions::board_timeout_ms

  explicit FaultyDrive(std::unique_ptr<hw::DriveInterface> inner) : inner_(std::move(inner)) {}
  std::string_view name() const override { return "faulty-drive"; }

  void SetFault(Fault fault, nav::Time now) {
    fault_ = fault;
    since_ = now;
  }

  void Send(const hw::JoystickCommand& command, nav::Time now) override {
    inner_->Send(command, now);
  }

  std::optional<hw::WheelTicks> PollTicks(nav::Time now) override {
    std::optional<hw::WheelTicks> ticks = inner_->PollTicks(now);
    if (!ticks) return ticks;
    switch (fault_) {
      case Fault::kEncodersFrozen:
        // The board keeps reporting, with new stamps, counts that no longer change.
        if (!frozen_) frozen_ = *ticks;
        ticks->left = frozen_->left;
        ticks->right = frozen_->right;
        break;
      case Fault::kEncoderJump:
        // The left counter leaps by 5 m of rim and counts on from there.
        ticks->left += 20000;
        break;
      case Fault::kBoardSilent:
        return std::nullopt;
      default:
        frozen_.reset();
        break;
    }
    return ticks;
  }

  hw::DriveStatus status(nav::Time now) const override {
    hw::DriveStatus s = inner_->status(now);
    auto add = [&](hw::DriveFault f, const std::string& why) {
      s.faults.push_back(f);
      s.detail += (s.detail.empty() ? "" : "; ") + why;
    };
    if (fault_ == Fault::kBoardSilent && nav::ToSeconds(now - since_) > kBoardTimeoutS) {
      s.connected = false;
      add(hw::DriveFault::kBoardSilent,
          "no valid frame from the drive board on /dev/ttyUSB0 for 300 ms (timeout 300 ms)");
    }
    if (fault_ == Fault::kBoardFault) {
      add(hw::DriveFault::kBoardFault,
          "drive board on /dev/ttyUSB0 reports fault motor_overcurrent (code 1, detail 412)");
    }
    return s;
  }

 private:
  std::unique_ptr<hw::DriveInterface> inner_;
  Fault fault_ = Fault::kNone;
  nav::Time since_{};
  std::optional<hw::WheelTicks> frozen_;
};

}  // namespace autochair::server::testing
