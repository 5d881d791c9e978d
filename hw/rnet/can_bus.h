#pragma once

// A CAN bus as the R-net drive needs it: queue one frame without waiting, read what arrived.
// The drive only sees this interface, so tests run it against an in-process fake bus
// (tests/hw/rnet/fake_can_bus.h) and the chair against SocketCAN (socket_can_bus.h).

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <variant>

#include "nav/core/status.h"

namespace autochair::hw::rnet {

// One classic CAN data frame (no CAN FD: R-net is classic CAN at 125 kbit/s).
struct CanFrame {
  std::uint32_t id = 0;   // 11-bit (standard) or 29-bit (extended) identifier
  bool extended = false;  // 29-bit identifier (R-net's joystick and heartbeat frames are)
  bool remote = false;    // remote transmission request: no data
  std::uint8_t dlc = 0;   // data length, 0..8 bytes
  std::array<std::uint8_t, 8> data{};  // bytes beyond dlc are zero
  friend bool operator==(const CanFrame&, const CanFrame&) = default;
};

// What the CAN controller reports about the bus (SocketCAN error frames, linux/can/error.h),
// as bits so one report can carry several. Platform-neutral so the fake bus can send them.
enum CanErrorBit : std::uint32_t {
  kCanErrorTxTimeout = 1u << 0,        // the driver gave up sending a frame
  kCanErrorLostArbitration = 1u << 1,  // another node won the bus (normal on a busy bus)
  kCanErrorWarning = 1u << 2,          // error counters passed 96 (warning level)
  kCanErrorPassive = 1u << 3,          // error counters passed 127: error passive
  kCanErrorOverflow = 1u << 4,         // the controller's RX or TX buffer overflowed
  kCanErrorProtocol = 1u << 5,         // bit, form or stuffing errors on the wire
  kCanErrorTransceiver = 1u << 6,      // CAN_H / CAN_L shorted or open
  kCanErrorNoAck = 1u << 7,            // nobody acknowledged our frame: no other node listens
  kCanErrorBusOff = 1u << 8,           // the controller left the bus (too many errors)
  kCanErrorBusError = 1u << 9,         // a bus error, unspecified
  kCanErrorRestarted = 1u << 10,       // the controller restarted after bus-off
  kCanErrorActive = 1u << 11,          // the controller is back to error active
};

struct CanErrorReport {
  std::uint32_t bits = 0;  // CanErrorBit
  friend bool operator==(const CanErrorReport&, const CanErrorReport&) = default;
};

// What a read brings: a frame another node sent, or the controller's report about the bus.
using CanReceived = std::variant<CanFrame, CanErrorReport>;

// Outcome of queueing a frame that did not fail the link.
enum class CanWrite {
  kQueued,  // handed to the kernel (or the fake bus) whole
  kBusy,    // the transmit queue is full: the frame was dropped, the link is still up
};

// Non-blocking CAN access. Errors are "can_io_error" statuses naming the interface and the
// system's reason; after one the bus is unusable and the caller opens a new one.
class CanBus {
 public:
  virtual ~CanBus() = default;
  virtual const std::string& interface_name() const = 0;
  // Queues one frame without waiting.
  virtual nav::Result<CanWrite> Send(const CanFrame& frame) = 0;
  // The next frame or error report already received, or nothing.
  virtual nav::Result<std::optional<CanReceived>> Receive() = 0;
};

// Opens a bus (the same interface each time): the drive reopens through it after a link error.
using CanBusOpener = std::function<nav::Result<std::unique_ptr<CanBus>>()>;

// Human-readable names of the bits set in `bits`, joined with ", " ("no acknowledgement, ...").
std::string DescribeCanErrors(std::uint32_t bits);

}  // namespace autochair::hw::rnet
