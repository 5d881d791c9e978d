#include "tests/hw/serial/fake_board.h"

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>

namespace autochair::hw::serial::fake {
using std::chrono::milliseconds;

std::unique_ptr<FakeBoard> FakeBoard::Create(FakeBoardOptions options) {
  // Raw from the start: with the default line discipline the slave would echo the board's own
  // frames back to it and mangle bytes such as 0x0D before the host configures the port.
  termios raw{};
  cfmakeraw(&raw);
  int master = -1;
  int slave = -1;
  char name[256] = {};
  if (openpty(&master, &slave, name, &raw, nullptr) != 0) return nullptr;
  fcntl(master, F_SETFL, fcntl(master, F_GETFL) | O_NONBLOCK);
  fcntl(master, F_SETFD, FD_CLOEXEC);
  fcntl(slave, F_SETFD, FD_CLOEXEC);
  return std::unique_ptr<FakeBoard>(new FakeBoard(options, master, slave, name));
}

FakeBoard::FakeBoard(FakeBoardOptions options, int master, int slave, std::string path)
    : options_(options), master_(master), slave_(slave), device_path_(std::move(path)) {
  boot_ = std::chrono::steady_clock::now();
  next_status_ = boot_;
  next_encoder_ = boot_;
}

FakeBoard::~FakeBoard() { Unplug(); }

void FakeBoard::Start() {
  if (thread_.joinable() || master_ < 0) return;
  stop_ = false;
  thread_ = std::thread([this] { Run(); });
}

void FakeBoard::Stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void FakeBoard::Unplug() {
  Stop();
  if (master_ >= 0) close(master_);
  if (slave_ >= 0) close(slave_);
  master_ = slave_ = -1;
}

void FakeBoard::Run() {
  while (!stop_) {
    pollfd pfd{master_, POLLIN, 0};
    poll(&pfd, 1, 2);
    const SteadyTime now = std::chrono::steady_clock::now();
    std::lock_guard lock(mu_);
    Receive(now);
    ApplyWatchdog(now);
    Transmit(now);
  }
}

void FakeBoard::Receive(SteadyTime now) {
  std::uint8_t buffer[256];
  for (;;) {
    const ssize_t n = read(master_, buffer, sizeof buffer);
    // EIO: no slave open at the moment (the host closed or died); EAGAIN: nothing there.
    if (n <= 0) return;
    if (deaf_) continue;
    decoded_.clear();
    decoder_.Feed({buffer, static_cast<std::size_t>(n)}, decoded_);
    for (const Message& m : decoded_) {
      const auto* command = std::get_if<Command>(&m.payload);
      if (!command) continue;
      ReceivedCommand received{m.seq, *command, now};
      commands_.push_back(received);
      last_command_ = received;
    }
  }
}

void FakeBoard::ApplyWatchdog(SteadyTime now) {
  const bool fresh = last_command_ && now - last_command_->at <= milliseconds(options_.watchdog_ms);
  if (fresh) {
    watchdog_expired_at_.reset();
  } else if (last_command_ && !watchdog_expired_at_) {
    watchdog_expired_at_ = now;
  }
  output_.watchdog_expired = !fresh;
  // An active fault holds the output at neutral whatever the commands say.
  const bool apply = fresh && fault_.code == 0;
  output_.forward = apply ? last_command_->command.forward : 0;
  output_.turn = apply ? last_command_->command.turn : 0;
}

void FakeBoard::Transmit(SteadyTime now) {
  while (!raw_.empty()) {
    WriteBytes(std::move(raw_.front()));
    raw_.pop_front();
  }
  if (silent_) return;
  if (fault_pending_) {
    SendMessage(fault_);
    fault_pending_ = false;
  }
  if (now >= next_encoder_) {
    SendMessage(EncoderReport{UptimeMs(now), left_, right_});
    next_encoder_ = now + milliseconds(options_.encoder_period_ms);
  }
  if (now >= next_status_) {
    SendMessage(StatusNow(now));
    next_status_ = now + milliseconds(options_.status_period_ms);
  }
}

BoardStatus FakeBoard::StatusNow(SteadyTime now) const {
  BoardStatus s;
  s.uptime_ms = UptimeMs(now);
  s.watchdog_expired = output_.watchdog_expired;
  s.fault_code = fault_.code;
  s.last_command_seq = last_command_ ? last_command_->seq : 0;
  s.rx_errors = static_cast<std::uint16_t>(decoder_.stats().errors());
  s.output_forward = static_cast<std::int8_t>(output_.forward);
  s.output_turn = static_cast<std::int8_t>(output_.turn);
  return s;
}

std::uint32_t FakeBoard::UptimeMs(SteadyTime now) const {
  const auto ms = std::chrono::duration_cast<milliseconds>(now - boot_).count();
  return options_.uptime_start_ms + static_cast<std::uint32_t>(ms);
}

void FakeBoard::SendMessage(const Payload& payload) {
  const EncodedFrame frame = Encode(Message{seq_++, payload});
  std::vector<std::uint8_t> bytes(frame.view().begin(), frame.view().end());
  if (corrupt_next_ > 0) {
    --corrupt_next_;
    bytes[bytes.size() / 2] ^= 0x10;
  } else if (truncate_next_ > 0) {
    --truncate_next_;
    const std::size_t from = 3;
    const std::size_t n = std::min<std::size_t>(truncate_bytes_, bytes.size() - from);
    bytes.erase(bytes.begin() + from, bytes.begin() + from + n);
  }
  ++frames_sent_;
  WriteBytes(std::move(bytes));
}

void FakeBoard::WriteBytes(std::vector<std::uint8_t> bytes) {
  // A UART with nobody listening loses what it sends: so does this one, when the buffer is full.
  const ssize_t written = write(master_, bytes.data(), bytes.size());
  (void)written;
}

void FakeBoard::SetTicks(std::int32_t left, std::int32_t right) {
  std::lock_guard lock(mu_);
  left_ = left;
  right_ = right;
}

void FakeBoard::SetFault(std::uint8_t code, std::uint16_t detail) {
  std::lock_guard lock(mu_);
  fault_ = FaultReport{code, detail};
  fault_pending_ = true;
}

void FakeBoard::SetSilent(bool silent) {
  std::lock_guard lock(mu_);
  silent_ = silent;
}

void FakeBoard::SetDeaf(bool deaf) {
  std::lock_guard lock(mu_);
  deaf_ = deaf;
}

void FakeBoard::Reboot() {
  std::lock_guard lock(mu_);
  boot_ = std::chrono::steady_clock::now();
  seq_ = 0;
  left_ = right_ = 0;
  last_command_.reset();
  fault_ = FaultReport{};
  decoder_.Reset();
}

void FakeBoard::CorruptNextFrames(int count) {
  std::lock_guard lock(mu_);
  corrupt_next_ = count;
}

void FakeBoard::DropBytesOfNextFrames(int count, int lost_bytes) {
  std::lock_guard lock(mu_);
  truncate_next_ = count;
  truncate_bytes_ = lost_bytes;
}

void FakeBoard::SendRaw(std::vector<std::uint8_t> bytes) {
  std::lock_guard lock(mu_);
  raw_.push_back(std::move(bytes));
}

std::vector<ReceivedCommand> FakeBoard::commands() const {
  std::lock_guard lock(mu_);
  return commands_;
}

BoardOutput FakeBoard::output() const {
  std::lock_guard lock(mu_);
  return output_;
}

std::optional<SteadyTime> FakeBoard::watchdog_expired_at() const {
  std::lock_guard lock(mu_);
  return watchdog_expired_at_;
}

DecoderStats FakeBoard::rx_stats() const {
  std::lock_guard lock(mu_);
  return decoder_.stats();
}

std::uint64_t FakeBoard::frames_sent() const {
  std::lock_guard lock(mu_);
  return frames_sent_;
}

bool Eventually(const std::function<bool()>& condition, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!condition()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(milliseconds(2));
  }
  return true;
}

}  // namespace autochair::hw::serial::fake
