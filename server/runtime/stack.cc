#include "server/runtime/stack.h"

namespace autochair::server {

nav::Status BuildStack(const Config& /*config*/, Runtime& /*runtime*/) {
  // The stack grows here as modules land: devices (simulated or real), perception, SLAM,
  // costmaps, planning, the navigator and, last before the drive, the safety gate.
  return nav::Status::Ok();
}

}  // namespace autochair::server
