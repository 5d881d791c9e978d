#pragma once

#include <memory>
#include <optional>
#include <string>

#include "hw/camera_interface.h"
#include "hw/replay/recording.h"

namespace autochair::hw {

// Plays a recording folder back as a camera: frame i is delivered once `now` has passed the
// first poll's time plus its offset in the recording, stamped with that replay time. At the end
// it stops delivering (the consumer then sees the camera go stale), or loops if asked.
class ReplayCamera final : public CameraInterface {
 public:
  static nav::Result<std::unique_ptr<ReplayCamera>> Open(const std::string& dir, bool loop);
  std::string_view name() const override { return "replay-camera"; }
  std::optional<nav::RgbdFrame> Poll(nav::Time now) override;
  CameraStatus status() const override { return status_; }
  bool finished() const { return finished_; }

 private:
  ReplayCamera(std::string dir, RecordingIndex index, bool loop)
      : dir_(std::move(dir)), index_(std::move(index)), loop_(loop) {}

  std::string dir_;
  RecordingIndex index_;
  bool loop_;
  std::optional<nav::Time> start_;
  std::size_t next_ = 0;
  double loop_offset_s_ = 0.0;
  bool finished_ = false;
  CameraStatus status_{true, 0, 0, ""};
};

}  // namespace autochair::hw
