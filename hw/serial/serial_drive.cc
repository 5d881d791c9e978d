#include "hw/serial/serial_drive.h"

#include <algorithm>
#include <chrono>
#include <string>
#include <utility>

#include "nav/core/log.h"

namespace autochair::hw::serial {
namespace {

using std::chrono::milliseconds;

constexpr const char* kLogModule = "serial_drive";
// One read's worth; a poll reads until the kernel has nothing more.
constexpr std::size_t kReadChunkBytes = 512;
// Far above what the board sends between two polls (115200 baud is 1152 bytes per 100 ms), so
// a device spewing bytes cannot hold the tick thread in PollTicks.
constexpr std::size_t kMaxReadBytesPerPoll = 64 * 1024;
// The board's clock cannot run seconds ahead of ours: a bigger jump is a reboot.
constexpr nav::Duration kMaxBoardClockLead = std::chrono::seconds(2);
// Commands must have been flowing this long before an expired watchdog means they are lost.
constexpr nav::Duration kCommandArrivalGrace = milliseconds(2 * kBoardWatchdogMs);

std::int8_t ToWire(int deflection) {
  return static_cast<std::int8_t>(std::clamp(deflection, -kMaxDeflection, kMaxDeflection));
}

std::int64_t ToMs(nav::Duration d) { return std::chrono::duration_cast<milliseconds>(d).count(); }

}  // namespace

nav::Status SerialDriveOptions::Validate() const {
  if (device.empty()) return nav::Status::Error("invalid_config", "device: must not be empty");
  if (!IsSupportedBaud(baud)) {
    return nav::Status::Error("invalid_config", "baud: unsupported rate " + std::to_string(baud));
  }
  // One lost command must not trip the board: two commands fit in every watchdog window.
  if (2 * command_period_ms > kBoardWatchdogMs) {
    return nav::Status::Error("invalid_config",
                              "command_period_ms: must be at most half the board's " +
                                  std::to_string(kBoardWatchdogMs) + " ms watchdog");
  }
  return nav::Status::Ok();
}

nav::Result<std::unique_ptr<SerialDrive>> SerialDrive::Open(const SerialDriveOptions& options) {
  if (nav::Status s = options.Validate(); !s.ok()) return s;
  nav::Result<SerialPort> port = SerialPort::Open(options.device, options.baud);
  if (!port.ok()) return port.status();
  LOG_INFO(kLogModule) << "opened " << options.device << " at " << options.baud << " baud";
  return std::unique_ptr<SerialDrive>(new SerialDrive(options, std::move(port).value()));
}

SerialDrive::SerialDrive(SerialDriveOptions options, SerialPort port)
    : options_(std::move(options)), port_(std::move(port)), read_buffer_(kReadChunkBytes) {}

SerialDrive::~SerialDrive() {
  if (!port_.is_open()) return;
  const EncodedFrame frame = Encode(Message{next_seq_, Command{}});
  // Best effort: if this fails the watchdog stops the chair anyway.
  (void)port_.Write(frame.view());
}

void SerialDrive::Send(const JoystickCommand& command, nav::Time now) {
  if (!EnsureOpen(now)) {
    ++stats_.commands_dropped;
    return;
  }
  const Command wire{ToWire(command.forward), ToWire(command.turn)};
  const nav::Duration since_write = now - last_write_;
  if (last_written_ && *last_written_ == wire && since_write >= nav::Duration::zero() &&
      since_write < milliseconds(options_.command_period_ms) / 2) {
    // A caller faster than the period must not flood the link; a changed command always goes.
    ++stats_.commands_coalesced;
    return;
  }
  WriteCommand(wire, now);
}

void SerialDrive::WriteCommand(const Command& command, nav::Time now) {
  const EncodedFrame frame = Encode(Message{next_seq_++, command});
  nav::Result<std::size_t> written = port_.Write(frame.view());
  if (!written.ok()) {
    ++stats_.commands_dropped;
    LinkFailed(written.status(), now);
    return;
  }
  if (*written < frame.size) {
    // A partial frame fails the board's CRC and its decoder resynchronises on the next one.
    ++stats_.commands_dropped;
    return;
  }
  ++stats_.commands_sent;
  if (!sending_since_ || now - last_write_ > milliseconds(kBoardWatchdogMs)) sending_since_ = now;
  last_written_ = command;
  last_write_ = now;
}

std::optional<WheelTicks> SerialDrive::PollTicks(nav::Time now) {
  if (EnsureOpen(now)) ReadAvailable(now);
  return std::exchange(pending_ticks_, std::nullopt);
}

void SerialDrive::ReadAvailable(nav::Time now) {
  messages_.clear();
  std::size_t total = 0;
  while (total < kMaxReadBytesPerPoll) {
    nav::Result<std::size_t> n = port_.Read(read_buffer_);
    if (!n.ok()) {
      LinkFailed(n.status(), now);
      break;
    }
    if (*n == 0) break;
    total += *n;
    decoder_.Feed({read_buffer_.data(), *n}, messages_);
  }
  // Frames that arrived before a failure are still true.
  for (const Message& m : messages_) Handle(m, now);
}

void SerialDrive::Handle(const Message& message, nav::Time now) {
  if (std::holds_alternative<Command>(message.payload)) {
    // Our own frames coming back (an echoing adapter, TX wired to RX) prove nothing about the
    // board, so they must not count as the board being alive.
    ++stats_.unexpected_frames;
    return;
  }
  last_rx_ = now;
  if (last_board_seq_) {
    stats_.board_frames_missed += static_cast<std::uint8_t>(message.seq - *last_board_seq_ - 1);
  }
  last_board_seq_ = message.seq;
  if (const auto* s = std::get_if<BoardStatus>(&message.payload)) OnStatus(*s, now);
  if (const auto* e = std::get_if<EncoderReport>(&message.payload)) OnEncoder(*e, now);
  if (const auto* f = std::get_if<FaultReport>(&message.payload)) OnFault(*f);
}

void SerialDrive::ObserveBoardTime(std::uint32_t board_ms, nav::Time now) {
  if (board_ms_.started()) {
    const std::int64_t step_ms = board_ms_.StepTo(board_ms);
    const nav::Duration host_elapsed = now - board_ms_seen_at_;
    if (step_ms < 0 || milliseconds(step_ms) > host_elapsed + kMaxBoardClockLead) {
      // A new counter base, not motion: continue the counts from where they were.
      ++stats_.board_restarts;
      LOG_WARNING(kLogModule) << "drive board on " << options_.device
                              << " restarted (its clock jumped by " << step_ms << " ms)";
      board_ms_.Restart();
      left_.Restart();
      right_.Restart();
      board_clock_.Reset();
      // A rebooted board waits for its first command: not a sign of a broken line.
      sending_since_.reset();
    }
  }
  board_ms_.Extend(board_ms);
  board_ms_seen_at_ = now;
}

void SerialDrive::OnStatus(const BoardStatus& status, nav::Time now) {
  ObserveBoardTime(status.uptime_ms, now);
  stats_.board_status = status;
  fault_code_ = status.fault_code;
  // The board reads nothing from us if its watchdog expired while we kept sending.
  const bool sending = sending_since_ && now - last_write_ <= milliseconds(kBoardWatchdogMs);
  const bool long_enough = sending && now - *sending_since_ > kCommandArrivalGrace;
  commands_not_arriving_ = status.watchdog_expired && long_enough;
}

void SerialDrive::OnEncoder(const EncoderReport& report, nav::Time now) {
  ObserveBoardTime(report.board_time_ms, now);
  WheelTicks ticks;
  ticks.left = left_.Extend(static_cast<std::uint32_t>(report.left));
  ticks.right = right_.Extend(static_cast<std::uint32_t>(report.right));
  // Odometry divides by stamp differences: keep them ordered even if the estimate moves back.
  ticks.stamp = std::max(board_clock_.ToHost(board_ms_.value(), now), last_stamp_);
  last_stamp_ = ticks.stamp;
  pending_ticks_ = ticks;
}

void SerialDrive::OnFault(const FaultReport& report) {
  if (report.code != fault_code_) {
    LOG_WARNING(kLogModule) << "drive board on " << options_.device << " fault "
                            << FaultCodeName(report.code) << " (code " << int{report.code}
                            << ", detail " << report.detail << ")";
  }
  stats_.fault_report = report;
  fault_code_ = report.code;
}

bool SerialDrive::EnsureOpen(nav::Time now) {
  if (port_.is_open()) return true;
  if (now < next_reopen_) return false;
  next_reopen_ = now + milliseconds(options_.reopen_interval_ms);
  nav::Result<SerialPort> port = SerialPort::Open(options_.device, options_.baud);
  if (!port.ok()) {
    // Logged once when the link failed; a retry every second would flood the journal.
    LOG_DEBUG(kLogModule) << port.status().message();
    link_error_ = port.status().message();
    return false;
  }
  port_ = std::move(port).value();
  ForgetBoardState();
  link_error_.clear();
  ++stats_.reopens;
  LOG_INFO(kLogModule) << "reopened " << options_.device;
  return true;
}

void SerialDrive::LinkFailed(const nav::Status& error, nav::Time now) {
  LOG_ERROR(kLogModule) << error.message();
  port_.Close();
  ++stats_.io_errors;
  link_error_ = error.message();
  next_reopen_ = now + milliseconds(options_.reopen_interval_ms);
}

void SerialDrive::ForgetBoardState() {
  decoder_.Reset();
  last_board_seq_.reset();
  board_ms_.Restart();
  left_.Restart();
  right_.Restart();
  board_clock_.Reset();
  last_written_.reset();
  sending_since_.reset();
  commands_not_arriving_ = false;
}

DriveStatus SerialDrive::status(nav::Time now) const {
  DriveStatus s;
  s.commands_sent = stats_.commands_sent;
  s.link_errors = decoder_.stats().errors() + stats_.io_errors;
  std::string detail;
  auto add = [&](DriveFault fault, const std::string& why) {
    s.faults.push_back(fault);
    detail += (detail.empty() ? "" : "; ") + why;
  };
  if (!port_.is_open()) {
    add(DriveFault::kLinkError, link_error_);
  } else if (commands_not_arriving_) {
    add(DriveFault::kLinkError, "drive board on " + options_.device +
                                    " receives no commands: its watchdog expired while the host "
                                    "was sending");
  }
  const milliseconds timeout(options_.board_timeout_ms);
  const bool heard = last_rx_ && now - *last_rx_ <= timeout;
  if (!heard && last_rx_) {
    add(DriveFault::kBoardSilent, "no valid frame from the drive board on " + options_.device +
                                      " for " + std::to_string(ToMs(now - *last_rx_)) +
                                      " ms (timeout " + std::to_string(timeout.count()) + " ms)");
  } else if (!heard) {
    add(DriveFault::kBoardSilent,
        "no valid frame from the drive board on " + options_.device + " yet");
  }
  if (fault_code_ != 0) {
    std::string why = "drive board on " + options_.device + " reports fault " +
                      FaultCodeName(fault_code_) + " (code " + std::to_string(fault_code_);
    if (stats_.fault_report && stats_.fault_report->code == fault_code_) {
      why += ", detail " + std::to_string(stats_.fault_report->detail);
    }
    add(DriveFault::kBoardFault, why + ")");
  }
  s.connected = port_.is_open() && heard;
  s.detail = detail;
  return s;
}

SerialDriveStats SerialDrive::stats() const {
  SerialDriveStats s = stats_;
  s.decoder = decoder_.stats();
  return s;
}

}  // namespace autochair::hw::serial
