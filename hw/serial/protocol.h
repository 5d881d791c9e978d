#pragma once

// The byte protocol between the host and the joystick emulator board (hw/README.md, "Serial
// joystick emulator protocol"). Pure code on bytes: no I/O, no clocks, no allocation except the
// caller's output vector, so it can be fuzzed and reused by a fake board in tests.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <variant>
#include <vector>

namespace autochair::hw::serial {

// Frame layout: SYNC0 SYNC1 TYPE SEQ LEN PAYLOAD[LEN] CRC_LO CRC_HI. The CRC covers TYPE..PAYLOAD.
inline constexpr std::uint8_t kSync0 = 0xA5;
inline constexpr std::uint8_t kSync1 = 0x5A;
inline constexpr std::size_t kHeaderBytes = 5;
inline constexpr std::size_t kCrcBytes = 2;
inline constexpr std::size_t kMaxPayloadBytes = 16;
inline constexpr std::size_t kMaxFrameBytes = kHeaderBytes + kMaxPayloadBytes + kCrcBytes;

// The board zeroes its joystick output when no valid COMMAND frame arrived for this long.
inline constexpr int kBoardWatchdogMs = 300;
// Deflections on the wire, like JoystickCommand: -100 .. 100.
inline constexpr int kMaxDeflection = 100;

enum class FrameType : std::uint8_t {
  kCommand = 0x01,  // host -> board
  kStatus = 0x81,   // board -> host
  kEncoder = 0x82,  // board -> host
  kFault = 0x83,    // board -> host
};

// Payload sizes, fixed per type; a frame of a known type with another LEN is rejected.
inline constexpr std::size_t kCommandPayloadBytes = 2;
inline constexpr std::size_t kStatusPayloadBytes = 11;
inline constexpr std::size_t kEncoderPayloadBytes = 12;
inline constexpr std::size_t kFaultPayloadBytes = 3;

// Host -> board, every 100 ms. It is also the host's heartbeat: the board's watchdog is fed only
// by valid commands, so a stale command can never be kept alive by anything else.
struct Command {
  std::int8_t forward = 0;  // -100 .. 100, forward positive
  std::int8_t turn = 0;     // -100 .. 100, counter-clockwise (left) positive
  friend bool operator==(const Command&, const Command&) = default;
};

// Board -> host, every 100 ms whether or not commands arrive: the board's heartbeat.
struct BoardStatus {
  std::uint32_t uptime_ms = 0;        // board clock, wraps after 49.7 days
  bool watchdog_expired = true;       // no valid command within the watchdog: output is neutral
  std::uint8_t fault_code = 0;        // active fault (FaultCode), 0 = none; authoritative
  std::uint8_t last_command_seq = 0;  // SEQ of the newest valid command the board accepted
  std::uint16_t rx_errors = 0;        // the board's receive errors so far, wrapping
  std::int8_t output_forward = 0;     // what the board applies to the chair right now
  std::int8_t output_turn = 0;
  friend bool operator==(const BoardStatus&, const BoardStatus&) = default;
};

// Board -> host, nominally every 50 ms: cumulative wheel encoder counts, wrapping int32.
struct EncoderReport {
  std::uint32_t board_time_ms = 0;  // board clock when the counters were sampled
  std::int32_t left = 0;            // both count up when the wheel rolls forward
  std::int32_t right = 0;
  friend bool operator==(const EncoderReport&, const EncoderReport&) = default;
};

// Board -> host, sent as soon as a fault appears, changes or clears (code 0).
struct FaultReport {
  std::uint8_t code = 0;     // FaultCode; 0 = cleared
  std::uint16_t detail = 0;  // code-specific value (FaultCodeName's documentation)
  friend bool operator==(const FaultReport&, const FaultReport&) = default;
};

// Fault codes of FaultReport and BoardStatus. Unknown non-zero codes are still faults.
enum class FaultCode : std::uint8_t {
  kNone = 0,
  kMotorOvercurrent = 1,  // detail: peak current, 0.1 A
  kControllerTrip = 2,    // detail: the factory controller's trip code
  kSupplyVoltage = 3,     // detail: supply voltage, 0.1 V
  kOutputMismatch = 4,    // detail: joystick output read back, DAC counts
  kBoardInternal = 5,     // detail: firmware-specific self-test code
};
const char* FaultCodeName(std::uint8_t code);

using Payload = std::variant<Command, BoardStatus, EncoderReport, FaultReport>;

// One decoded or to-be-encoded frame.
struct Message {
  std::uint8_t seq = 0;  // per sender, +1 per frame, wrapping; gaps reveal lost frames
  Payload payload;
  friend bool operator==(const Message&, const Message&) = default;
};

// CRC-16/CCITT-FALSE: poly 0x1021, init 0xFFFF, no reflection, no final xor.
// Check value: "123456789" -> 0x29B1.
std::uint16_t Crc16CcittFalse(std::span<const std::uint8_t> bytes, std::uint16_t crc = 0xFFFF);

// A frame on the wire, built without allocation.
struct EncodedFrame {
  std::array<std::uint8_t, kMaxFrameBytes> bytes{};
  std::size_t size = 0;
  std::span<const std::uint8_t> view() const { return {bytes.data(), size}; }
};

// Frames any TYPE; `payload` must fit in kMaxPayloadBytes (checked, aborts in debug builds).
EncodedFrame EncodeFrame(std::uint8_t type, std::uint8_t seq,
                         std::span<const std::uint8_t> payload);
// Frames a message. Deflections outside -100..100 are clamped: the board would reject them.
EncodedFrame Encode(const Message& message);

// What the decoder saw, so far. Errors are counted per event, not per byte.
struct DecoderStats {
  std::uint64_t frames = 0;           // valid messages produced
  std::uint64_t crc_errors = 0;       // complete candidate frames whose CRC did not match
  std::uint64_t header_errors = 0;    // LEN impossible for its TYPE
  std::uint64_t payload_errors = 0;   // CRC valid but a field out of range (deflection > 100)
  std::uint64_t garbage_runs = 0;     // stretches of non-frame bytes skipped while in sync
  std::uint64_t unknown_frames = 0;   // CRC valid, TYPE unknown: skipped, not an error
  std::uint64_t bytes_discarded = 0;  // bytes that ended up in no valid frame
  std::uint64_t errors() const {
    return crc_errors + header_errors + payload_errors + garbage_runs;
  }
};

// A streaming decoder: feed it bytes in any chunks, it returns the valid messages in order.
// After lost bytes, garbage or a bad CRC it drops one byte and rescans, so a broken frame never
// swallows the good frame behind it. Memory is one frame; no input can make it grow.
class Decoder {
 public:
  // Appends every message completed by `bytes` to `out`.
  void Feed(std::span<const std::uint8_t> bytes, std::vector<Message>& out);
  // Forgets a partial frame (the link was reopened) but keeps the statistics.
  void Reset();
  const DecoderStats& stats() const { return stats_; }
  std::size_t buffered_bytes() const { return size_; }

 private:
  void Push(std::uint8_t byte, std::vector<Message>& out);
  // Consumes complete frames and garbage at the front of the buffer.
  void Scan(std::vector<Message>& out);
  // Drops `n` bytes from the front; `error_counted` says whether the cause is already counted.
  void Discard(std::size_t n, bool error_counted);
  void Accept(std::size_t frame_bytes);

  std::array<std::uint8_t, kMaxFrameBytes> buffer_{};
  std::size_t size_ = 0;
  // True while skipping bytes after an error, so one incident counts once. Starts true: a port
  // opened in the middle of a frame sees its tail, which is not an error.
  bool resyncing_ = true;
  DecoderStats stats_;
};

// Extends a wrapping 32-bit wire counter (ticks, board clock) to 64 bits. Correct as long as the
// counter moves by less than 2^31 between two reports.
class CounterExtender {
 public:
  // The extended value of `raw`. The first value is `raw` read as int32.
  std::int64_t Extend(std::uint32_t raw);
  // The counter restarted from an unknown value (board reboot, new board): the next raw value
  // continues from the current extended value instead of jumping.
  void Restart() { has_last_ = false; }
  // The signed step from the previous raw value to `raw` (0 before there is one).
  std::int64_t StepTo(std::uint32_t raw) const {
    return has_last_ ? static_cast<std::int32_t>(raw - last_raw_) : 0;
  }
  bool started() const { return started_; }
  std::int64_t value() const { return value_; }

 private:
  bool started_ = false;
  bool has_last_ = false;
  std::uint32_t last_raw_ = 0;
  std::int64_t value_ = 0;
};

}  // namespace autochair::hw::serial
