#include "hw/driver/frame_monitor.h"

#include <cstring>

namespace autochair::hw {

bool FrameMonitor::Accept(const nav::RgbdFrame& next, const nav::RgbdFrame* previous) {
  const char* why = nullptr;
  if (previous != nullptr) {
    if (next.stamp <= previous->stamp) {
      why = "the same frame repeated (stamp not newer)";
    } else if (!next.depth_mm.empty() && next.depth_mm.size() == previous->depth_mm.size() &&
               std::memcmp(next.depth_mm.data(), previous->depth_mm.data(),
                           next.depth_mm.size() * sizeof(next.depth_mm[0])) == 0) {
      // Noise makes the first few pixels differ in a live image: memcmp stops there.
      why = "the same image repeated with new stamps";
    }
  }
  if (why == nullptr) {
    problem_.clear();
    run_ = 0;
    return true;
  }
  ++refused_;
  ++run_;
  problem_ = std::string("camera frames frozen: ") + why + ", " + std::to_string(run_) + " frame" +
             (run_ == 1 ? "" : "s") + " in a row";
  return false;
}

}  // namespace autochair::hw
