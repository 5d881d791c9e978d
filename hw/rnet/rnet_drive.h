#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "hw/drive_interface.h"
#include "hw/rnet/can_bus.h"
#include "nav/core/options.h"
#include "nav/core/status.h"

namespace autochair::hw::rnet {

struct RnetDriveOptions {
  std::string interface = "can0";    // SocketCAN interface wired to the chair's R-net bus
  int joystick_device = 1;           // X of the joystick frame id 0x02000X00 (read off candump)
  int speed_cap_percent = 50;        // deflections are clamped to +-this, % of full deflection
  int command_timeout_ms = 300;      // no Send for this long: neutral frames, ms
  int neutral_hold_ms = 200;         // then neutral for this long, then no frames at all, ms
  int tx_stall_timeout_ms = 50;      // while sending: no frame queued for this long = flooded, ms
  int bus_error_hold_ms = 500;       // an error frame keeps the link fault this long, ms
  int bus_silent_timeout_ms = 1500;  // board_silent after this long without any other node; 0 off
  int reopen_interval_ms = 1000;     // after a link error, retry opening this often, ms

  template <class V>
  void VisitFields(V& v) {
    v.Field("interface", interface,
            "SocketCAN interface on the chair's R-net bus (can0; vcan0 for a dry run)");
    v.Field("joystick_device", joystick_device,
            "device number X of the joystick frame id 0x02000X00, as candump shows the chair's "
            "own joystick module",
            nav::Range{0, 15});
    v.Field("speed_cap_percent", speed_cap_percent,
            "deflections are clamped to +-this, % of full deflection (on top of the chair's own "
            "speed setting)",
            nav::Range{0, 100});
    v.Field("command_timeout_ms", command_timeout_ms,
            "no command from the driver for this long: the host sends neutral, ms",
            nav::Range{150, 1000});
    v.Field("neutral_hold_ms", neutral_hold_ms,
            "after the command timeout, neutral frames for this long, then none at all, ms",
            nav::Range{50, 2000});
    v.Field("tx_stall_timeout_ms", tx_stall_timeout_ms,
            "while sending, no frame accepted by the CAN queue for this long is a link fault, ms",
            nav::Range{20, 1000});
    v.Field("bus_error_hold_ms", bus_error_hold_ms,
            "a CAN error frame (no acknowledgement, error passive, ...) is a link fault for this "
            "long, ms",
            nav::Range{100, 10000});
    v.Field("bus_silent_timeout_ms", bus_silent_timeout_ms,
            "board_silent after this long without a frame from any other node (the power module "
            "talks every 250 ms); 0 turns the check off (vcan dry run), ms",
            nav::Range{0, 60000});
    v.Field("reopen_interval_ms", reopen_interval_ms,
            "after a link error, how often reopening the CAN socket is tried, ms",
            nav::Range{50, 60000});
  }
  nav::Status Validate() const;
};

// Counters beyond DriveStatus, for metrics and tests.
struct RnetDriveStats {
  std::uint64_t joystick_frames_sent = 0;     // joystick frames queued whole
  std::uint64_t heartbeats_sent = 0;          // heartbeat frames queued whole
  std::uint64_t frames_dropped = 0;           // not queued: bus closed or transmit queue full
  std::uint64_t commands_clamped = 0;         // Send calls whose deflection exceeded the cap
  std::uint64_t io_errors = 0;                // failed opens, reads, writes
  std::uint64_t reopens = 0;                  // successful reopenings after a link error
  std::uint64_t frames_received = 0;          // data frames from other nodes
  std::uint64_t error_frames = 0;             // error reports from the CAN controller
  std::uint64_t foreign_joystick_frames = 0;  // another node sending on our joystick id
  std::uint64_t command_timeouts = 0;  // times the driver's commands stopped (neutral, then off)
};

// What the host is transmitting.
enum class RnetTxState {
  kSilent,   // nothing: before the first command, after neutral_hold_ms, or after Close
  kDriving,  // the newest command, every 10 ms, and the heartbeat every 100 ms
  kNeutral,  // the command timed out: neutral every 10 ms (and the heartbeat) for neutral_hold_ms
};

// The chair's drive as an R-net joystick module on a CAN bus (hw/README.md, "R-net joystick
// emulation (SocketCAN)"). Deterministic: every decision follows the `now` passed in. Send only
// records the command; Service(now) is the pump that sends the joystick frame every 10 ms and
// the heartbeat every 100 ms and reads the bus. The driver's 10 Hz tick cannot pace 10 ms
// frames, so on the chair RnetDriveThread calls Service at NextDue(); tests call it on a manual
// clock. When the commands stop for command_timeout_ms the host sends neutral for
// neutral_hold_ms and then nothing at all, so the controller's own timeout holds the chair.
// R-net has no encoder feedback: PollTicks never returns counts.
// Not thread-safe (RnetDriveThread serialises the calls). No call blocks.
class RnetDrive final : public DriveInterface {
 public:
  // Options are validated here ("invalid_config"). A bus that cannot be opened is not an error
  // here: the drive starts with a link fault in status() and retries every reopen_interval_ms.
  static nav::Result<std::unique_ptr<RnetDrive>> Create(const RnetDriveOptions& options,
                                                        CanBusOpener opener, nav::Time now);
  // Close(): one neutral joystick frame, then silence.
  ~RnetDrive() override;

  std::string_view name() const override { return "rnet"; }
  // Records the command, clamped to +-speed_cap_percent; sends nothing itself. After silence
  // it starts a new run: the next Service sends the first frames at once.
  void Send(const JoystickCommand& command, nav::Time now) override;
  // R-net has no encoders: never any counts, so odometry must come from elsewhere
  // (hw/README.md). Reads nothing either: Service reads the bus.
  std::optional<WheelTicks> PollTicks(nav::Time now) override;
  // kLinkError: the bus is closed (open or I/O failed, interface down), it is flooded (no frame
  // queued for tx_stall_timeout_ms while sending), bus-off, error frames within
  // bus_error_hold_ms, another node sends on our joystick id, or the drive was closed.
  // kBoardSilent: no frame from any other node within bus_silent_timeout_ms (or none yet),
  // when enabled. `connected`: the bus is open and (if checked) another node was heard.
  // `detail` joins the reasons of all active faults.
  DriveStatus status(nav::Time now) const override;

  // The pump: reopens a failed bus when due, reads what arrived (bounded per call) and sends
  // the frames that are due at `now`, at most one of each kind per call: a late call sends one
  // frame, never a burst of catch-up frames.
  void Service(nav::Time now);
  // When Service next has a frame to send (`now` + one joystick period while silent).
  nav::Time NextDue(nav::Time now) const;
  // Sends one neutral joystick frame (if the bus is open) and stops for good: later Send and
  // Service calls send nothing. Idempotent.
  void Close();

  RnetTxState tx_state() const { return tx_state_; }
  RnetDriveStats stats() const { return stats_; }
  const RnetDriveOptions& options() const { return options_; }
  std::uint32_t joystick_id() const { return joystick_id_; }

 private:
  RnetDrive(RnetDriveOptions options, CanBusOpener opener);

  bool EnsureOpen(nav::Time now);
  void LinkFailed(const nav::Status& error, nav::Time now);
  void ReceiveAvailable(nav::Time now);
  void OnFrame(const CanFrame& frame, nav::Time now);
  void OnError(const CanErrorReport& report, nav::Time now);
  void UpdateTxState(nav::Time now);
  void TransmitDue(nav::Time now);
  // True when the frame was queued.
  bool Write(const CanFrame& frame, nav::Time now);
  bool transmitting() const { return tx_state_ != RnetTxState::kSilent; }

  RnetDriveOptions options_;
  CanBusOpener opener_;
  std::unique_ptr<CanBus> bus_;
  std::uint32_t joystick_id_ = 0;
  bool closed_ = false;
  nav::Time last_now_{};  // time never goes backwards inside the drive

  // Transmit side.
  JoystickCommand command_;                // newest command, clamped
  std::optional<nav::Time> last_command_;  // when Send last ran
  RnetTxState tx_state_ = RnetTxState::kSilent;
  nav::Time next_joystick_{};
  nav::Time next_heartbeat_{};
  nav::Time last_tx_ok_{};  // newest queued frame, or the start of the current run

  // Receive side.
  std::optional<nav::Time> last_rx_;  // newest data frame from another node
  std::optional<nav::Time> last_bus_error_;
  std::uint32_t last_error_bits_ = 0;
  bool bus_off_ = false;
  std::optional<nav::Time> last_foreign_joystick_;

  std::string link_error_;  // why the bus is closed; empty while open
  nav::Time next_reopen_{};
  RnetDriveStats stats_;
};

// RnetDrive with its pump: a thread that sleeps until NextDue() (at most one joystick period)
// and calls Service, on the steady wall clock (nav::WallClock, the real-time runner's clock).
// Every call, the pump's included, uses that clock's time, not the caller's `now`, so the
// fail-safe timing cannot be fooled by a caller on another clock. Send wakes the pump, so a
// run starts at once. Destruction stops the pump and closes the drive: one neutral frame, then
// silence. If the process dies, the frames stop with it and the controller's own timeout stops
// the chair; if the tick thread stalls, the command timeout does.
class RnetDriveThread final : public DriveInterface {
 public:
  explicit RnetDriveThread(std::unique_ptr<RnetDrive> drive);
  ~RnetDriveThread() override;
  RnetDriveThread(const RnetDriveThread&) = delete;
  RnetDriveThread& operator=(const RnetDriveThread&) = delete;

  std::string_view name() const override { return "rnet"; }
  void Send(const JoystickCommand& command, nav::Time now) override;
  std::optional<WheelTicks> PollTicks(nav::Time now) override;
  DriveStatus status(nav::Time now) const override;

  RnetDriveStats stats() const;
  RnetTxState tx_state() const;

 private:
  struct Pump;
  std::unique_ptr<Pump> pump_;
};

// The chair's R-net drive: SocketCAN on options.interface behind its pump thread, on the
// steady wall clock. Fails only for invalid options; a bus that is down is a link fault.
nav::Result<std::unique_ptr<DriveInterface>> OpenRnetDrive(const RnetDriveOptions& options);

}  // namespace autochair::hw::rnet
