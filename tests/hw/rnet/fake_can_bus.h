#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "hw/drive_types.h"
#include "hw/rnet/can_bus.h"
#include "nav/core/clock.h"

namespace autochair::hw::rnet::fake {

struct SentFrame {
  nav::Time at;  // the network clock's time when the drive queued it
  CanFrame frame;
  int bus = 0;  // which opening of the bus sent it (0 = the first)
};

// The wire, the kernel and the other nodes of an R-net bus, in process, for tests. The drive
// opens buses through Opener(); the test records what they send, feeds them frames and error
// reports, and makes the interface fail the ways a real one does. Thread-safe, so the pump
// thread of RnetDriveThread can use it. `clock` stamps the sent frames and must outlive it.
class FakeCanNetwork {
 public:
  explicit FakeCanNetwork(const nav::Clock& clock, std::string interface_name = "can0")
      : clock_(clock), interface_(std::move(interface_name)) {}

  // Opens a new bus on this network each call (fails while SetOpenError is set).
  CanBusOpener Opener();

  // Failures.
  void SetOpenError(std::optional<std::string> error);  // e.g. "no such CAN interface"
  void SetInterfaceDown(bool down);  // opens work, every read/write fails with ENETDOWN
  void SetTxQueueFull(bool full);    // every write answers kBusy (bus flooded)

  // What the other nodes and the controller say; the next Receive of the open bus returns it.
  void Inject(const CanReceived& received);
  void InjectMany(const CanFrame& frame, int count);

  // Observations.
  std::vector<SentFrame> sent() const;
  int opens() const;          // successful openings
  int open_attempts() const;  // all of them
  std::size_t pending_rx() const;

 private:
  class Bus;
  friend class Bus;

  const nav::Clock& clock_;
  const std::string interface_;
  mutable std::mutex mu_;
  std::optional<std::string> open_error_;
  bool down_ = false;
  bool tx_full_ = false;
  std::deque<CanReceived> rx_;
  std::vector<SentFrame> sent_;
  int opens_ = 0;
  int open_attempts_ = 0;
};

// The joystick frames among `sent` (in order) and the heartbeats.
std::vector<SentFrame> JoystickFrames(const std::vector<SentFrame>& sent);
std::vector<SentFrame> Heartbeats(const std::vector<SentFrame>& sent);

// What an R-net controller applies at `t`, modelled: the newest joystick frame sent at or before
// `t`, or neutral when there is none within `timeout` (its own "joystick missing" stop).
JoystickCommand ControllerOutputAt(const std::vector<SentFrame>& sent, nav::Time t,
                                   nav::Duration timeout);

}  // namespace autochair::hw::rnet::fake
