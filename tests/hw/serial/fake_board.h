#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "hw/serial/protocol.h"

namespace autochair::hw::serial::fake {

using SteadyTime = std::chrono::steady_clock::time_point;

struct FakeBoardOptions {
  int watchdog_ms = kBoardWatchdogMs;  // output goes neutral this long after the last command
  int status_period_ms = 20;           // faster than the real board's 100 ms: quick tests
  int encoder_period_ms = 20;
  std::uint32_t uptime_start_ms = 0;  // board clock at power-up (near 2^32 to test wrapping)
};

struct ReceivedCommand {
  std::uint8_t seq = 0;
  Command command;
  SteadyTime at;
};

// What the board applies to the chair's joystick input right now.
struct BoardOutput {
  int forward = 0;
  int turn = 0;
  bool watchdog_expired = true;
};

// The board side of the protocol on the master end of a pseudo-terminal, in its own thread, in
// real time: it decodes commands, applies them under its watchdog, and sends status, encoder and
// fault frames, optionally damaged on the way. The host opens device_path(), the slave end.
class FakeBoard {
 public:
  // nullptr when no pseudo-terminal can be had.
  static std::unique_ptr<FakeBoard> Create(FakeBoardOptions options = {});
  ~FakeBoard();
  FakeBoard(const FakeBoard&) = delete;
  FakeBoard& operator=(const FakeBoard&) = delete;

  // Separate from Create so a test can fork before any thread exists.
  void Start();
  void Stop();
  const std::string& device_path() const { return device_path_; }

  // Board behaviour.
  void SetTicks(std::int32_t left, std::int32_t right);
  void SetFault(std::uint8_t code, std::uint16_t detail);  // code 0 clears; sends FAULT at once
  void SetSilent(bool silent);  // sends nothing (a dead TX line); once it returns, no frame follows
  void SetDeaf(bool deaf);      // ignores every received byte (a dead RX line)
  void Reboot();                // clock, counters, SEQ and output restart from zero

  // Damage on the board -> host wire.
  void CorruptNextFrames(int count);                      // one flipped bit in each
  void DropBytesOfNextFrames(int count, int lost_bytes);  // bytes lost from each one's middle
  void SendRaw(std::vector<std::uint8_t> bytes);
  // Closes both ends of the pseudo-terminal, like pulling the USB adapter.
  void Unplug();

  // Observations.
  std::vector<ReceivedCommand> commands() const;
  BoardOutput output() const;
  // When the watchdog last expired (the output went neutral for want of a command), by the
  // board's clock; nullopt while it has not expired since the first command.
  std::optional<SteadyTime> watchdog_expired_at() const;
  DecoderStats rx_stats() const;
  std::uint64_t frames_sent() const;

 private:
  FakeBoard(FakeBoardOptions options, int master, int slave, std::string path);
  void Run();
  void Receive(SteadyTime now);
  void ApplyWatchdog(SteadyTime now);
  void Transmit(SteadyTime now);
  void SendMessage(const Payload& payload);
  void WriteBytes(std::vector<std::uint8_t> bytes);
  std::uint32_t UptimeMs(SteadyTime now) const;
  BoardStatus StatusNow(SteadyTime now) const;

  const FakeBoardOptions options_;
  int master_ = -1;
  int slave_ = -1;  // held open so the master never sees a hang-up before the host opens
  const std::string device_path_;
  std::thread thread_;
  std::atomic<bool> stop_{false};

  mutable std::mutex mu_;  // guards everything below
  Decoder decoder_;
  std::vector<Message> decoded_;
  std::vector<ReceivedCommand> commands_;
  std::optional<ReceivedCommand> last_command_;
  BoardOutput output_;
  std::optional<SteadyTime> watchdog_expired_at_;
  bool silent_ = false;
  bool deaf_ = false;
  SteadyTime boot_;
  std::uint8_t seq_ = 0;
  std::int32_t left_ = 0;
  std::int32_t right_ = 0;
  FaultReport fault_;
  bool fault_pending_ = false;
  SteadyTime next_status_;
  SteadyTime next_encoder_;
  int corrupt_next_ = 0;
  int truncate_next_ = 0;
  int truncate_bytes_ = 0;
  std::deque<std::vector<std::uint8_t>> raw_;
  std::uint64_t frames_sent_ = 0;
};

// Polls `condition` every 2 ms until it holds (true) or `timeout` passes (false). Deadlines in
// tests are generous: a loaded machine may be slow, never wrong.
bool Eventually(const std::function<bool()>& condition,
                std::chrono::milliseconds timeout = std::chrono::seconds(10));

}  // namespace autochair::hw::serial::fake
