#pragma once

#include <optional>
#include <string_view>

#include "hw/drive_types.h"
#include "nav/core/time.h"

namespace autochair::hw {

// The chair's drive as the driver sees it: joystick deflections out, encoder counts in.
// Implementations: the simulator's drive, the serial joystick emulator, R-net over CAN.
// Calls never block; they come from the tick thread at 10 Hz.
class DriveInterface {
 public:
  virtual ~DriveInterface() = default;
  virtual std::string_view name() const = 0;
  // Sends deflections to the chair. The implementation keeps the link alive (heartbeats) and
  // relies on the far side's own timeout to stop the chair when the host stops sending.
  virtual void Send(const JoystickCommand& command, nav::Time now) = 0;
  // The newest encoder counts received since the last call, if any.
  virtual std::optional<WheelTicks> PollTicks(nav::Time now) = 0;
  virtual DriveStatus status(nav::Time now) const = 0;
};

}  // namespace autochair::hw
