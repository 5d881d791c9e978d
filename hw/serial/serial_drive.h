#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hw/drive_interface.h"
#include "hw/serial/board_clock.h"
#include "hw/serial/protocol.h"
#include "hw/serial/serial_port.h"
#include "nav/core/options.h"
#include "nav/core/status.h"

namespace autochair::hw::serial {

struct SerialDriveOptions {
  std::string device = "/dev/ttyUSB0";  // the board's serial device
  int baud = 115200;                    // line speed, baud (the board's firmware setting)
  int command_period_ms = 100;          // how often the driver calls Send, ms (10 Hz)
  int board_timeout_ms = 300;           // board_silent when no valid board frame for this, ms
  int reopen_interval_ms = 1000;        // after a link error, retry opening this often, ms

  template <class V>
  void VisitFields(V& v) {
    v.Field("device", device,
            "serial device of the joystick emulator board; a udev symlink such as "
            "/dev/autochair-drive keeps its name when the adapter is re-plugged");
    v.OneOf("baud", baud, "line speed, baud",
            {9600, 19200, 38400, 57600, 115200, 230400, 460800, 921600});
    v.Field("command_period_ms", command_period_ms,
            "interval of the driver's commands, ms; an unchanged command is written at most "
            "twice per period",
            nav::Range{10, 1000});
    v.Field("board_timeout_ms", board_timeout_ms,
            "board_silent after this long without a valid frame from the board, ms (the board "
            "sends a status every 100 ms)",
            nav::Range{200, 10000});
    v.Field("reopen_interval_ms", reopen_interval_ms,
            "after a link error, how often reopening the device is tried, ms",
            nav::Range{50, 60000});
  }
  nav::Status Validate() const;
};

// Counters beyond DriveStatus, for metrics and tests.
struct SerialDriveStats {
  std::uint64_t commands_sent = 0;        // command frames handed whole to the kernel
  std::uint64_t commands_coalesced = 0;   // unchanged repeats not written (rate limit)
  std::uint64_t commands_dropped = 0;     // not written whole: link down or kernel buffer full
  std::uint64_t io_errors = 0;            // failed reads/writes/opens, hang-ups
  std::uint64_t reopens = 0;              // successful reopenings after a link error
  std::uint64_t board_frames_missed = 0;  // gaps in the board's SEQ
  std::uint64_t board_restarts = 0;       // the board's clock restarted (reboot)
  std::uint64_t unexpected_frames = 0;    // valid host->board frames read back (echo, loopback)
  DecoderStats decoder;
  std::optional<BoardStatus> board_status;  // newest STATUS frame
  std::optional<FaultReport> fault_report;  // newest FAULT frame
};

// The chair's drive through the joystick emulator board on a serial port (hw/README.md).
// Send writes one COMMAND frame per call (the caller's 10 Hz is the heartbeat); nothing else
// ever writes a command, so when the process dies or the tick thread stalls, the board's own
// watchdog zeroes the joystick within 300 ms. PollTicks reads and decodes whatever arrived;
// status() judges the board from what the last PollTicks read.
// Not thread-safe: one tick thread calls it. No call blocks.
class SerialDrive final : public DriveInterface {
 public:
  // Opens the device; an error names it. Options are validated here too.
  static nav::Result<std::unique_ptr<SerialDrive>> Open(const SerialDriveOptions& options);
  // Sends a neutral command so an orderly exit stops the chair at once, not at the watchdog.
  ~SerialDrive() override;

  std::string_view name() const override { return "serial"; }
  // Encodes and writes without waiting. Deflections are clamped to -100..100. When the link is
  // down or the kernel buffer is full the command is dropped (counted), never queued: a late
  // command is worse than none, the next tick sends a fresh one.
  void Send(const JoystickCommand& command, nav::Time now) override;
  // Reads everything available, decodes it and returns the newest encoder counts, extended to
  // 64 bits and stamped on the host clock at the board's sampling instant.
  std::optional<WheelTicks> PollTicks(nav::Time now) override;
  // kLinkError while the device is failed (or the board is not getting our commands),
  // kBoardSilent when no valid frame arrived within board_timeout_ms (or none yet),
  // kBoardFault while the board reports a fault. `connected`: the port is open and the board
  // was heard within the timeout. `detail` joins the reasons of all active faults.
  DriveStatus status(nav::Time now) const override;

  SerialDriveStats stats() const;
  const SerialDriveOptions& options() const { return options_; }

 private:
  SerialDrive(SerialDriveOptions options, SerialPort port);

  // Reopens a failed link, at most once per reopen_interval_ms. True when the port is open.
  bool EnsureOpen(nav::Time now);
  void LinkFailed(const nav::Status& error, nav::Time now);
  // Forgets what depended on the old board connection (counter bases, clock, SEQ).
  void ForgetBoardState();
  void ReadAvailable(nav::Time now);
  void Handle(const Message& message, nav::Time now);
  void ObserveBoardTime(std::uint32_t board_ms, nav::Time now);
  void OnStatus(const BoardStatus& status, nav::Time now);
  void OnEncoder(const EncoderReport& report, nav::Time now);
  void OnFault(const FaultReport& report);
  void WriteCommand(const Command& command, nav::Time now);

  SerialDriveOptions options_;
  SerialPort port_;
  Decoder decoder_;
  std::vector<std::uint8_t> read_buffer_;
  std::vector<Message> messages_;  // reused across polls

  // Transmit side.
  std::uint8_t next_seq_ = 0;
  std::optional<Command> last_written_;
  nav::Time last_write_{};
  std::optional<nav::Time> sending_since_;  // start of the current unbroken run of commands

  // Receive side.
  std::optional<nav::Time> last_rx_;  // poll time of the newest valid board frame
  std::optional<std::uint8_t> last_board_seq_;
  CounterExtender board_ms_;
  nav::Time board_ms_seen_at_{};
  CounterExtender left_;
  CounterExtender right_;
  BoardClock board_clock_;
  nav::Time last_stamp_{};
  std::optional<WheelTicks> pending_ticks_;
  std::uint8_t fault_code_ = 0;
  bool commands_not_arriving_ = false;

  std::string link_error_;  // why the port is closed; empty while open
  nav::Time next_reopen_{};
  SerialDriveStats stats_;
};

}  // namespace autochair::hw::serial
