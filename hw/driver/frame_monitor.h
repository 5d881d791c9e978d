#pragma once

#include <cstdint>
#include <string>

#include "nav/core/rgbd_frame.h"

namespace autochair::hw {

// Tells new camera data from a frozen driver's repeats. A camera that stops capturing but whose
// driver keeps delivering does one of two things: it hands out its last buffer again as it was
// (the same stamp: OpenNI2 and V4L2 re-reading a stalled stream), or a layer above the device
// re-stamps that buffer on arrival (new stamps, the same image). Both would look fresh to an age
// check on the stamp alone. A real depth sensor never repeats an image bit for bit (per-pixel
// depth noise changes every frame), so an identical depth image is a repeat. Refused frames are
// not new data: the newest accepted frame ages, and the safety gate stops the chair once it is
// older than its limit.
class FrameMonitor {
 public:
  // True when `next` is new data: its stamp is later than `previous`'s and its depth image
  // differs. `previous` is the newest frame accepted so far (null before the first).
  bool Accept(const nav::RgbdFrame& next, const nav::RgbdFrame* previous);

  // Why the newest frame was refused ("camera frames frozen: ..."), empty once a frame is
  // accepted again.
  const std::string& problem() const { return problem_; }
  std::uint64_t refused() const { return refused_; }  // frames refused so far

 private:
  std::string problem_;
  std::uint64_t refused_ = 0;
  std::uint64_t run_ = 0;  // consecutive refusals
};

}  // namespace autochair::hw
