#include "hw/rnet/rnet_drive.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <utility>

#include "hw/rnet/rnet_frames.h"
#include "hw/rnet/socket_can_bus.h"
#include "nav/core/clock.h"
#include "nav/core/log.h"

namespace autochair::hw::rnet {
namespace {

using std::chrono::milliseconds;

constexpr const char* kLogModule = "rnet_drive";
constexpr milliseconds kJoystickPeriod(kJoystickPeriodMs);
constexpr milliseconds kHeartbeatPeriod(kHeartbeatPeriodMs);
// At 125 kbit/s the bus carries at most about 1100 frames/s, 11 per joystick period: a poll that
// finds more than this is being flooded and must not hold the pump.
constexpr int kMaxReceivesPerService = 256;
// Error reports that only inform: arbitration lost to a higher-priority frame is how CAN works,
// the warning level precedes error passive (which is reported), "restarted" and "active" are
// recoveries.
constexpr std::uint32_t kBenignErrors =
    kCanErrorLostArbitration | kCanErrorWarning | kCanErrorRestarted | kCanErrorActive;

std::int64_t ToMs(nav::Duration d) { return std::chrono::duration_cast<milliseconds>(d).count(); }

int Cap(int deflection, int cap) { return std::clamp(deflection, -cap, cap); }

// "02000100": the id as candump prints it.
std::string IdText(std::uint32_t id) { return ToCandump(EncodeJoystick(id, {})).substr(0, 8); }

}  // namespace

nav::Status RnetDriveOptions::Validate() const {
  if (!IsValidInterfaceName(interface)) {
    return nav::Status::Error("invalid_config",
                              "interface: \"" + interface +
                                  "\" is not a network interface name (1..15 letters, digits, "
                                  "'.', '_', '-')");
  }
  if (joystick_device < 0 || joystick_device > 15) {
    return nav::Status::Error("invalid_config", "joystick_device: must be 0..15");
  }
  if (speed_cap_percent < 0 || speed_cap_percent > kMaxDeflection) {
    return nav::Status::Error("invalid_config", "speed_cap_percent: must be 0..100");
  }
  // The driver sends every 100 ms: the timeout must survive one late tick.
  if (command_timeout_ms < 150) {
    return nav::Status::Error("invalid_config",
                              "command_timeout_ms: must be at least 150 (the driver's 10 Hz "
                              "tick plus a late one)");
  }
  // A stall shorter than a few joystick periods is ordinary scheduling jitter.
  if (tx_stall_timeout_ms < 2 * kJoystickPeriodMs) {
    return nav::Status::Error("invalid_config", "tx_stall_timeout_ms: must be at least " +
                                                    std::to_string(2 * kJoystickPeriodMs));
  }
  if (neutral_hold_ms < 5 * kJoystickPeriodMs) {
    return nav::Status::Error("invalid_config", "neutral_hold_ms: must be at least " +
                                                    std::to_string(5 * kJoystickPeriodMs));
  }
  if (bus_silent_timeout_ms != 0 && bus_silent_timeout_ms < 2 * kHeartbeatPeriodMs) {
    return nav::Status::Error("invalid_config",
                              "bus_silent_timeout_ms: must be 0 (off) or at least " +
                                  std::to_string(2 * kHeartbeatPeriodMs));
  }
  if (bus_error_hold_ms <= 0 || reopen_interval_ms <= 0) {
    return nav::Status::Error("invalid_config",
                              "bus_error_hold_ms and reopen_interval_ms: must be positive");
  }
  return nav::Status::Ok();
}

nav::Result<std::unique_ptr<RnetDrive>> RnetDrive::Create(const RnetDriveOptions& options,
                                                          CanBusOpener opener, nav::Time now) {
  if (nav::Status s = options.Validate(); !s.ok()) return s;
  if (!opener) return nav::Status::Error("invalid_config", "rnet drive: no CAN bus opener");
  std::unique_ptr<RnetDrive> drive(new RnetDrive(options, std::move(opener)));
  drive->last_now_ = now;
  nav::Result<std::unique_ptr<CanBus>> bus = drive->opener_();
  if (bus.ok()) {
    drive->bus_ = std::move(bus).value();
    LOG_INFO(kLogModule) << "R-net joystick emulation on " << options.interface << ", joystick id "
                         << IdText(drive->joystick_id_) << ", speed cap "
                         << options.speed_cap_percent << "%";
  } else {
    // Not fatal: the interface may come up later (boot order, a re-plugged adapter).
    LOG_ERROR(kLogModule) << bus.status().message();
    drive->link_error_ = bus.status().message();
    ++drive->stats_.io_errors;
    drive->next_reopen_ = now + milliseconds(options.reopen_interval_ms);
  }
  return drive;
}

RnetDrive::RnetDrive(RnetDriveOptions options, CanBusOpener opener)
    : options_(std::move(options)),
      opener_(std::move(opener)),
      joystick_id_(JoystickId(options_.joystick_device)) {}

RnetDrive::~RnetDrive() { Close(); }

void RnetDrive::Close() {
  if (closed_) return;
  // Best effort: if this frame is lost the controller's own timeout stops the chair anyway.
  if (bus_) (void)Write(EncodeJoystick(joystick_id_, {}), last_now_);
  closed_ = true;
  tx_state_ = RnetTxState::kSilent;
}

void RnetDrive::Send(const JoystickCommand& command, nav::Time now) {
  now = std::max(now, last_now_);
  last_now_ = now;
  if (closed_) {
    ++stats_.frames_dropped;
    return;
  }
  const int cap = options_.speed_cap_percent;
  const JoystickCommand capped{Cap(command.forward, cap), Cap(command.turn, cap)};
  if (!(capped == command)) ++stats_.commands_clamped;
  command_ = capped;
  last_command_ = now;
  if (tx_state_ == RnetTxState::kSilent) {
    // A new run: its first frames go out at the next Service, the cadence starts there.
    tx_state_ = RnetTxState::kDriving;
    next_joystick_ = now;
    next_heartbeat_ = now;
    last_tx_ok_ = now;
  } else {
    tx_state_ = RnetTxState::kDriving;
  }
}

std::optional<WheelTicks> RnetDrive::PollTicks(nav::Time) { return std::nullopt; }

void RnetDrive::Service(nav::Time now) {
  now = std::max(now, last_now_);
  last_now_ = now;
  if (closed_) return;
  if (EnsureOpen(now)) ReceiveAvailable(now);
  UpdateTxState(now);
  TransmitDue(now);
}

nav::Time RnetDrive::NextDue(nav::Time now) const {
  if (!transmitting()) return now + kJoystickPeriod;
  return std::max(now, std::min(next_joystick_, next_heartbeat_));
}

void RnetDrive::UpdateTxState(nav::Time now) {
  if (!transmitting() || !last_command_) return;
  const nav::Duration age = now - *last_command_;
  const milliseconds timeout(options_.command_timeout_ms);
  if (age <= timeout) return;  // still driving
  if (age <= timeout + milliseconds(options_.neutral_hold_ms)) {
    if (tx_state_ == RnetTxState::kDriving) {
      ++stats_.command_timeouts;
      LOG_WARNING(kLogModule) << "no drive command for " << ToMs(age)
                              << " ms: sending neutral, then stopping the R-net frames";
    }
    tx_state_ = RnetTxState::kNeutral;
    return;
  }
  // The controller now sees no joystick frames: its own timeout holds the chair stopped.
  if (tx_state_ == RnetTxState::kDriving) ++stats_.command_timeouts;
  tx_state_ = RnetTxState::kSilent;
  LOG_WARNING(kLogModule) << "no drive command for " << ToMs(age) << " ms: R-net frames stopped";
}

void RnetDrive::TransmitDue(nav::Time now) {
  if (!transmitting()) return;
  const JoystickCommand out = tx_state_ == RnetTxState::kDriving ? command_ : JoystickCommand{};
  // One frame of each kind per call. The schedule keeps its grid (next += period) so a pump that
  // wakes a little late does not drift; one that is a whole period late restarts the grid at
  // now instead of sending the missed frames in a burst.
  auto due = [now](nav::Time& next, nav::Duration period) {
    if (now < next) return false;
    next += period;
    if (next <= now) next = now + period;
    return true;
  };
  if (due(next_joystick_, kJoystickPeriod)) {
    if (!bus_) {
      ++stats_.frames_dropped;
    } else if (Write(EncodeJoystick(joystick_id_, out), now)) {
      ++stats_.joystick_frames_sent;
    }
  }
  if (due(next_heartbeat_, kHeartbeatPeriod)) {
    if (!bus_) {
      ++stats_.frames_dropped;
    } else if (Write(EncodeHeartbeat(), now)) {
      ++stats_.heartbeats_sent;
    }
  }
}

bool RnetDrive::Write(const CanFrame& frame, nav::Time now) {
  nav::Result<CanWrite> written = bus_->Send(frame);
  if (!written.ok()) {
    ++stats_.frames_dropped;
    LinkFailed(written.status(), now);
    return false;
  }
  if (*written == CanWrite::kBusy) {
    // Dropped, never retried: a late joystick frame is worse than none, the next one is fresh.
    ++stats_.frames_dropped;
    return false;
  }
  last_tx_ok_ = now;
  return true;
}

void RnetDrive::ReceiveAvailable(nav::Time now) {
  for (int i = 0; i < kMaxReceivesPerService && bus_; ++i) {
    nav::Result<std::optional<CanReceived>> received = bus_->Receive();
    if (!received.ok()) {
      LinkFailed(received.status(), now);
      return;
    }
    if (!received->has_value()) return;
    if (const auto* frame = std::get_if<CanFrame>(&**received)) OnFrame(*frame, now);
    if (const auto* error = std::get_if<CanErrorReport>(&**received)) OnError(*error, now);
  }
}

void RnetDrive::OnFrame(const CanFrame& frame, nav::Time now) {
  ++stats_.frames_received;
  last_rx_ = now;
  // SocketCAN does not hand us our own frames: this is another joystick module (the chair's
  // own, or a second autochair) fighting ours for the same id.
  if (frame.extended && frame.id == joystick_id_) {
    if (!last_foreign_joystick_ ||
        now - *last_foreign_joystick_ > milliseconds(options_.bus_error_hold_ms)) {
      LOG_ERROR(kLogModule) << "another node sends joystick frames on "
                            << options_.interface << " with our id: " << ToCandump(frame);
    }
    ++stats_.foreign_joystick_frames;
    last_foreign_joystick_ = now;
  }
}

void RnetDrive::OnError(const CanErrorReport& report, nav::Time now) {
  ++stats_.error_frames;
  if (report.bits & (kCanErrorRestarted | kCanErrorActive)) bus_off_ = false;
  if (report.bits & kCanErrorBusOff) {
    if (!bus_off_) LOG_ERROR(kLogModule) << options_.interface << ": CAN controller is bus-off";
    bus_off_ = true;
  }
  const std::uint32_t serious = report.bits & ~kBenignErrors;
  if (serious == 0) return;
  if (!last_bus_error_ || now - *last_bus_error_ > milliseconds(options_.bus_error_hold_ms)) {
    LOG_WARNING(kLogModule) << options_.interface << ": CAN bus errors: "
                            << DescribeCanErrors(serious);
  }
  last_bus_error_ = now;
  last_error_bits_ = serious;
}

bool RnetDrive::EnsureOpen(nav::Time now) {
  if (bus_) return true;
  if (closed_ || now < next_reopen_) return false;
  next_reopen_ = now + milliseconds(options_.reopen_interval_ms);
  nav::Result<std::unique_ptr<CanBus>> bus = opener_();
  if (!bus.ok()) {
    // Logged when the link failed; a retry every second would flood the journal.
    LOG_DEBUG(kLogModule) << bus.status().message();
    link_error_ = bus.status().message();
    ++stats_.io_errors;
    return false;
  }
  bus_ = std::move(bus).value();
  link_error_.clear();
  bus_off_ = false;  // a new socket: the controller's state is reported afresh
  last_tx_ok_ = now;
  ++stats_.reopens;
  LOG_INFO(kLogModule) << "reopened " << options_.interface;
  return true;
}

void RnetDrive::LinkFailed(const nav::Status& error, nav::Time now) {
  LOG_ERROR(kLogModule) << error.message();
  bus_.reset();
  ++stats_.io_errors;
  link_error_ = error.message();
  next_reopen_ = now + milliseconds(options_.reopen_interval_ms);
}

DriveStatus RnetDrive::status(nav::Time now) const {
  DriveStatus s;
  s.commands_sent = stats_.joystick_frames_sent;
  s.link_errors = stats_.io_errors + stats_.error_frames + stats_.frames_dropped;
  std::string detail;
  auto add = [&](DriveFault fault, const std::string& why) {
    s.faults.push_back(fault);
    detail += (detail.empty() ? "" : "; ") + why;
  };
  const std::string& iface = options_.interface;
  const milliseconds hold(options_.bus_error_hold_ms);
  if (closed_) {
    add(DriveFault::kLinkError, "R-net drive on " + iface + " is closed");
  } else if (!bus_) {
    add(DriveFault::kLinkError,
        link_error_.empty() ? "CAN bus " + iface + " is not open" : link_error_);
  } else {
    if (bus_off_) {
      add(DriveFault::kLinkError, "CAN controller on " + iface +
                                      " is bus-off (wiring, termination or bitrate; restart it: "
                                      "ip link set " +
                                      iface + " type can restart-ms 100)");
    }
    const nav::Duration since_tx = now - last_tx_ok_;
    if (transmitting() && since_tx > milliseconds(options_.tx_stall_timeout_ms)) {
      add(DriveFault::kLinkError,
          "CAN bus " + iface + " flooded: no frame could be queued for " +
              std::to_string(ToMs(since_tx)) +
              " ms (transmit queue full: bus overloaded, or no node acknowledges our frames)");
    }
    if (last_bus_error_ && now - *last_bus_error_ <= hold) {
      add(DriveFault::kLinkError,
          "CAN bus errors on " + iface + ": " + DescribeCanErrors(last_error_bits_));
    }
    if (last_foreign_joystick_ && now - *last_foreign_joystick_ <= hold) {
      add(DriveFault::kLinkError,
          "another node sends joystick frames on " + iface + " with our id " +
              IdText(joystick_id_) +
              " (the chair's own joystick module, or a second host): two joysticks fight");
    }
  }
  bool heard = true;
  if (options_.bus_silent_timeout_ms > 0) {
    const milliseconds timeout(options_.bus_silent_timeout_ms);
    heard = last_rx_ && now - *last_rx_ <= timeout;
    if (!heard && last_rx_) {
      add(DriveFault::kBoardSilent, "no frame from the R-net controller on " + iface + " for " +
                                        std::to_string(ToMs(now - *last_rx_)) + " ms (timeout " +
                                        std::to_string(timeout.count()) + " ms)");
    } else if (!heard) {
      add(DriveFault::kBoardSilent, "no frame from the R-net controller on " + iface + " yet");
    }
  }
  s.connected = !closed_ && bus_ != nullptr && heard;
  s.detail = detail;
  return s;
}

// ---------------------------------------------------------------------------------------------
// RnetDriveThread

struct RnetDriveThread::Pump {
  std::unique_ptr<RnetDrive> drive;
  nav::WallClock clock;
  mutable std::mutex mu;  // guards drive, stop, kicked
  std::condition_variable cv;
  bool stop = false;
  bool kicked = false;  // Send asked for a prompt Service
  std::thread thread;

  static std::chrono::steady_clock::time_point ToSteady(nav::Time t) {
    // WallClock is steady_clock on the same epoch.
    return std::chrono::steady_clock::time_point(
        std::chrono::duration_cast<std::chrono::steady_clock::duration>(t.time_since_epoch()));
  }

  void Run() {
    std::unique_lock lock(mu);
    while (!stop) {
      const nav::Time now = clock.Now();
      drive->Service(now);
      const nav::Time wake = std::min(drive->NextDue(now), now + kJoystickPeriod);
      cv.wait_until(lock, ToSteady(wake), [this] { return stop || kicked; });
      kicked = false;
    }
  }
};

RnetDriveThread::RnetDriveThread(std::unique_ptr<RnetDrive> drive)
    : pump_(std::make_unique<Pump>()) {
  pump_->drive = std::move(drive);
  pump_->thread = std::thread([p = pump_.get()] { p->Run(); });
}

RnetDriveThread::~RnetDriveThread() {
  {
    std::lock_guard lock(pump_->mu);
    pump_->stop = true;
  }
  pump_->cv.notify_all();
  pump_->thread.join();
  pump_->drive->Close();
}

void RnetDriveThread::Send(const JoystickCommand& command, nav::Time) {
  {
    std::lock_guard lock(pump_->mu);
    pump_->drive->Send(command, pump_->clock.Now());
    pump_->kicked = true;
  }
  pump_->cv.notify_all();
}

std::optional<WheelTicks> RnetDriveThread::PollTicks(nav::Time) { return std::nullopt; }

DriveStatus RnetDriveThread::status(nav::Time) const {
  std::lock_guard lock(pump_->mu);
  return pump_->drive->status(pump_->clock.Now());
}

RnetDriveStats RnetDriveThread::stats() const {
  std::lock_guard lock(pump_->mu);
  return pump_->drive->stats();
}

RnetTxState RnetDriveThread::tx_state() const {
  std::lock_guard lock(pump_->mu);
  return pump_->drive->tx_state();
}

nav::Result<std::unique_ptr<DriveInterface>> OpenRnetDrive(const RnetDriveOptions& options) {
  nav::Result<std::unique_ptr<RnetDrive>> drive =
      RnetDrive::Create(options, SocketCanOpener(options.interface), nav::WallClock().Now());
  if (!drive.ok()) return drive.status();
  return std::unique_ptr<DriveInterface>(
      std::make_unique<RnetDriveThread>(std::move(drive).value()));
}

}  // namespace autochair::hw::rnet
