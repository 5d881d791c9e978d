#pragma once

#include <memory>
#include <optional>
#include <string>

#include "hw/rnet/can_bus.h"
#include "nav/core/status.h"

namespace autochair::hw::rnet {

// Linux network interface names: 1..15 characters (IFNAMSIZ - 1) of letters, digits, '.', '_'
// and '-'.
bool IsValidInterfaceName(const std::string& name);

// A SocketCAN raw socket bound to one interface (can0, or vcan0 for a dry run), non-blocking so
// no call waits on a wedged bus. It receives every frame of the other nodes (not its own) and
// the controller's error frames. Linux only: elsewhere Open fails with a clear message.
class SocketCanBus final : public CanBus {
 public:
  // Errors: "invalid_config" (bad interface name), "can_open_failed" (no CAN support in the
  // kernel, no such interface, not a CAN interface), each naming the interface and the reason.
  static nav::Result<std::unique_ptr<SocketCanBus>> Open(const std::string& interface_name);
  ~SocketCanBus() override;
  SocketCanBus(const SocketCanBus&) = delete;
  SocketCanBus& operator=(const SocketCanBus&) = delete;

  const std::string& interface_name() const override { return interface_; }
  // kBusy when the kernel's transmit queue is full (ENOBUFS, EAGAIN): the frame is dropped, not
  // queued for later. A "can_io_error" otherwise, e.g. ENETDOWN when the interface is down.
  nav::Result<CanWrite> Send(const CanFrame& frame) override;
  // A "can_io_error" when the interface went down or away (ENETDOWN, ENODEV).
  nav::Result<std::optional<CanReceived>> Receive() override;

 private:
  SocketCanBus(int fd, std::string interface_name)
      : fd_(fd), interface_(std::move(interface_name)) {}
  nav::Status IoError(const char* operation, int error) const;

  int fd_ = -1;
  std::string interface_;
};

// Opens SocketCanBus on `interface_name` each time it is called.
CanBusOpener SocketCanOpener(std::string interface_name);

}  // namespace autochair::hw::rnet
