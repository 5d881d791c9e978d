#include "hw/replay/replay_camera.h"

namespace autochair::hw {

nav::Result<std::unique_ptr<ReplayCamera>> ReplayCamera::Open(const std::string& dir, bool loop) {
  auto index = ReadRecordingIndex(dir);
  if (!index.ok()) return index.status();
  if (index->frames.empty()) {
    return nav::Status::Error("bad_recording", dir + "/frames.txt lists no frames");
  }
  return std::unique_ptr<ReplayCamera>(new ReplayCamera(dir, std::move(index).value(), loop));
}

std::optional<nav::RgbdFrame> ReplayCamera::Poll(nav::Time now) {
  if (!start_) start_ = now;
  const double elapsed = nav::ToSeconds(now - *start_);
  const double t0 = index_.frames.front().timestamp_s;
  std::optional<std::size_t> due;
  while (!finished_) {
    if (next_ >= index_.frames.size()) {
      if (!loop_) {
        finished_ = true;
        status_.connected = false;
        status_.detail = "end of recording";
        break;
      }
      // One frame period after the last frame, start again.
      const double span = index_.frames.back().timestamp_s - t0;
      loop_offset_s_ += span + (index_.frames.size() > 1 ? span / (index_.frames.size() - 1) : 0.1);
      next_ = 0;
    }
    if (index_.frames[next_].timestamp_s - t0 + loop_offset_s_ > elapsed) break;
    due = next_++;  // older due frames are skipped: only the newest is delivered
  }
  if (!due) return std::nullopt;
  auto frame = ReadRecordedFrame(dir_, index_, *due);
  if (!frame.ok()) {
    ++status_.errors;
    status_.detail = frame.status().message();
    return std::nullopt;
  }
  frame->stamp = *start_ + nav::FromSeconds(index_.frames[*due].timestamp_s - t0 + loop_offset_s_);
  frame->sequence = status_.frames++;
  return std::move(frame).value();
}

}  // namespace autochair::hw
