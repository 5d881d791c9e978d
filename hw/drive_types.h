#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "nav/core/time.h"

namespace autochair::hw {

// Joystick deflections as the chair's factory controller takes them.
struct JoystickCommand {
  int forward = 0;  // -100 (full reverse) .. 100 (full forward)
  int turn = 0;     // -100 (full right) .. 100 (full left), counter-clockwise positive
  friend bool operator==(const JoystickCommand&, const JoystickCommand&) = default;
};

// Cumulative encoder counts of the two drive wheels (they wrap only after 2^63 ticks).
struct WheelTicks {
  nav::Time stamp{};  // when the counts were sampled
  std::int64_t left = 0;
  std::int64_t right = 0;  // both count up when the wheel rolls forward
};

// Why a drive cannot be trusted right now. Any active fault stops the chair.
enum class DriveFault {
  kNone = 0,
  kBoardSilent,    // no heartbeat or report from the drive board within its timeout
  kBoardFault,     // the board reported a fault (motor, overcurrent, controller error)
  kEncoderFrozen,  // encoders did not move while the chair was commanded to move
  kEncoderJump,    // an encoder jumped by more than is physically possible
  kLinkError,      // the serial/CAN link failed (device gone, I/O error)
  kContact,        // simulator: the footprint touched something
};

const char* DriveFaultName(DriveFault fault);

struct DriveStatus {
  bool connected = false;
  std::vector<DriveFault> faults;  // active faults; empty when healthy
  std::string detail;              // human-readable reason of the newest fault
  std::uint64_t commands_sent = 0;
  std::uint64_t link_errors = 0;  // bad checksums, lost bytes, bus errors counted so far
};

}  // namespace autochair::hw
