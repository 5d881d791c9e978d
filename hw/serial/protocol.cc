#include "hw/serial/protocol.h"

#include <algorithm>
#include <cassert>
#include <cstring>
#include <optional>

namespace autochair::hw::serial {
namespace {

// All multi-byte fields are little-endian, the native order of the board's microcontroller.
class Writer {
 public:
  void U8(std::uint8_t v) { bytes_[size_++] = v; }
  void I8(std::int8_t v) { U8(static_cast<std::uint8_t>(v)); }
  void U16(std::uint16_t v) {
    U8(static_cast<std::uint8_t>(v));
    U8(static_cast<std::uint8_t>(v >> 8));
  }
  void U32(std::uint32_t v) {
    U16(static_cast<std::uint16_t>(v));
    U16(static_cast<std::uint16_t>(v >> 16));
  }
  void I32(std::int32_t v) { U32(static_cast<std::uint32_t>(v)); }
  std::span<const std::uint8_t> view() const { return {bytes_.data(), size_}; }

 private:
  std::array<std::uint8_t, kMaxPayloadBytes> bytes_{};
  std::size_t size_ = 0;
};

class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}
  std::uint8_t U8() { return bytes_[pos_++]; }
  std::int8_t I8() { return static_cast<std::int8_t>(U8()); }
  std::uint16_t U16() {
    const std::uint16_t lo = U8();
    return static_cast<std::uint16_t>(lo | (U8() << 8));
  }
  std::uint32_t U32() {
    const std::uint32_t lo = U16();
    return lo | (static_cast<std::uint32_t>(U16()) << 16);
  }
  std::int32_t I32() { return static_cast<std::int32_t>(U32()); }

 private:
  std::span<const std::uint8_t> bytes_;
  std::size_t pos_ = 0;
};

std::int8_t ClampDeflection(std::int8_t v) {
  return static_cast<std::int8_t>(std::clamp<int>(v, -kMaxDeflection, kMaxDeflection));
}

bool ValidDeflection(std::int8_t v) { return v >= -kMaxDeflection && v <= kMaxDeflection; }

std::optional<std::size_t> PayloadBytesOf(std::uint8_t type) {
  switch (static_cast<FrameType>(type)) {
    case FrameType::kCommand:
      return kCommandPayloadBytes;
    case FrameType::kStatus:
      return kStatusPayloadBytes;
    case FrameType::kEncoder:
      return kEncoderPayloadBytes;
    case FrameType::kFault:
      return kFaultPayloadBytes;
  }
  return std::nullopt;
}

// Visitor building each payload; returns the frame type it belongs to.
struct PayloadWriter {
  Writer& w;
  FrameType operator()(const Command& c) const {
    w.I8(ClampDeflection(c.forward));
    w.I8(ClampDeflection(c.turn));
    return FrameType::kCommand;
  }
  FrameType operator()(const BoardStatus& s) const {
    w.U32(s.uptime_ms);
    w.U8(s.watchdog_expired ? 0x01 : 0x00);
    w.U8(s.fault_code);
    w.U8(s.last_command_seq);
    w.U16(s.rx_errors);
    w.I8(ClampDeflection(s.output_forward));
    w.I8(ClampDeflection(s.output_turn));
    return FrameType::kStatus;
  }
  FrameType operator()(const EncoderReport& e) const {
    w.U32(e.board_time_ms);
    w.I32(e.left);
    w.I32(e.right);
    return FrameType::kEncoder;
  }
  FrameType operator()(const FaultReport& f) const {
    w.U8(f.code);
    w.U16(f.detail);
    return FrameType::kFault;
  }
};

// The payload of a frame whose TYPE and LEN were already checked; nullopt when a field is out
// of range.
std::optional<Payload> ParsePayload(FrameType type, std::span<const std::uint8_t> bytes) {
  Reader r(bytes);
  switch (type) {
    case FrameType::kCommand: {
      Command c;
      c.forward = r.I8();
      c.turn = r.I8();
      if (!ValidDeflection(c.forward) || !ValidDeflection(c.turn)) return std::nullopt;
      return c;
    }
    case FrameType::kStatus: {
      BoardStatus s;
      s.uptime_ms = r.U32();
      // Only bit 0 is defined; other bits are reserved for later firmware and ignored.
      s.watchdog_expired = (r.U8() & 0x01) != 0;
      s.fault_code = r.U8();
      s.last_command_seq = r.U8();
      s.rx_errors = r.U16();
      s.output_forward = r.I8();
      s.output_turn = r.I8();
      if (!ValidDeflection(s.output_forward) || !ValidDeflection(s.output_turn)) {
        return std::nullopt;
      }
      return s;
    }
    case FrameType::kEncoder: {
      EncoderReport e;
      e.board_time_ms = r.U32();
      e.left = r.I32();
      e.right = r.I32();
      return e;
    }
    case FrameType::kFault: {
      FaultReport f;
      f.code = r.U8();
      f.detail = r.U16();
      return f;
    }
  }
  return std::nullopt;
}

}  // namespace

const char* FaultCodeName(std::uint8_t code) {
  switch (static_cast<FaultCode>(code)) {
    case FaultCode::kNone:
      return "none";
    case FaultCode::kMotorOvercurrent:
      return "motor_overcurrent";
    case FaultCode::kControllerTrip:
      return "controller_trip";
    case FaultCode::kSupplyVoltage:
      return "supply_voltage";
    case FaultCode::kOutputMismatch:
      return "output_mismatch";
    case FaultCode::kBoardInternal:
      return "board_internal";
  }
  return "unknown";
}

std::uint16_t Crc16CcittFalse(std::span<const std::uint8_t> bytes, std::uint16_t crc) {
  // Bitwise rather than table-driven: frames are at most 21 bytes at 10-20 Hz, and the board's
  // firmware can use the very same loop.
  for (const std::uint8_t byte : bytes) {
    crc ^= static_cast<std::uint16_t>(byte << 8);
    for (int bit = 0; bit < 8; ++bit) {
      crc = (crc & 0x8000) ? static_cast<std::uint16_t>((crc << 1) ^ 0x1021)
                           : static_cast<std::uint16_t>(crc << 1);
    }
  }
  return crc;
}

EncodedFrame EncodeFrame(std::uint8_t type, std::uint8_t seq,
                         std::span<const std::uint8_t> payload) {
  assert(payload.size() <= kMaxPayloadBytes);
  const std::size_t length = std::min(payload.size(), kMaxPayloadBytes);
  EncodedFrame frame;
  auto& b = frame.bytes;
  b[0] = kSync0;
  b[1] = kSync1;
  b[2] = type;
  b[3] = seq;
  b[4] = static_cast<std::uint8_t>(length);
  std::copy_n(payload.begin(), length, b.begin() + kHeaderBytes);
  const std::uint16_t crc = Crc16CcittFalse({b.data() + 2, 3 + length});
  b[kHeaderBytes + length] = static_cast<std::uint8_t>(crc);
  b[kHeaderBytes + length + 1] = static_cast<std::uint8_t>(crc >> 8);
  frame.size = kHeaderBytes + length + kCrcBytes;
  return frame;
}

EncodedFrame Encode(const Message& message) {
  Writer w;
  const FrameType type = std::visit(PayloadWriter{w}, message.payload);
  return EncodeFrame(static_cast<std::uint8_t>(type), message.seq, w.view());
}

void Decoder::Feed(std::span<const std::uint8_t> bytes, std::vector<Message>& out) {
  for (const std::uint8_t byte : bytes) Push(byte, out);
}

void Decoder::Reset() {
  stats_.bytes_discarded += size_;
  size_ = 0;
  resyncing_ = true;
}

void Decoder::Push(std::uint8_t byte, std::vector<Message>& out) {
  if (size_ == 0 && byte != kSync0) {
    // Fast path for garbage: nothing to shift.
    if (!resyncing_) ++stats_.garbage_runs;
    resyncing_ = true;
    ++stats_.bytes_discarded;
    return;
  }
  // Scan() leaves less than one complete frame buffered, so there is always room.
  assert(size_ < buffer_.size());
  buffer_[size_++] = byte;
  Scan(out);
}

void Decoder::Scan(std::vector<Message>& out) {
  while (size_ > 0) {
    if (buffer_[0] != kSync0 || (size_ >= 2 && buffer_[1] != kSync1)) {
      Discard(1, false);
      continue;
    }
    if (size_ < kHeaderBytes) return;
    const std::uint8_t type = buffer_[2];
    const std::size_t length = buffer_[4];
    const std::optional<std::size_t> expected = PayloadBytesOf(type);
    // Checked before waiting for the payload, so a corrupted LEN cannot stall the stream.
    if (expected ? length != *expected : length > kMaxPayloadBytes) {
      ++stats_.header_errors;
      Discard(1, true);
      continue;
    }
    const std::size_t total = kHeaderBytes + length + kCrcBytes;
    if (size_ < total) return;
    const std::uint16_t crc = Crc16CcittFalse({buffer_.data() + 2, 3 + length});
    const std::uint16_t wire_crc = static_cast<std::uint16_t>(
        buffer_[kHeaderBytes + length] | (buffer_[kHeaderBytes + length + 1] << 8));
    if (crc != wire_crc) {
      // The frame start may be a false SYNC inside a broken frame: rescan from the next byte.
      ++stats_.crc_errors;
      Discard(1, true);
      continue;
    }
    if (!expected) {
      // A later protocol version's frame: skip it whole without calling it an error.
      ++stats_.unknown_frames;
      stats_.bytes_discarded += total;
      Accept(total);
      continue;
    }
    std::optional<Payload> payload =
        ParsePayload(static_cast<FrameType>(type), {buffer_.data() + kHeaderBytes, length});
    if (!payload) {
      // The CRC says these bytes are one real frame: drop it whole.
      ++stats_.payload_errors;
      Discard(total, true);
      continue;
    }
    out.push_back(Message{buffer_[3], std::move(*payload)});
    ++stats_.frames;
    Accept(total);
  }
}

void Decoder::Discard(std::size_t n, bool error_counted) {
  if (!error_counted && !resyncing_) ++stats_.garbage_runs;
  resyncing_ = true;
  stats_.bytes_discarded += n;
  std::memmove(buffer_.data(), buffer_.data() + n, size_ - n);
  size_ -= n;
}

void Decoder::Accept(std::size_t frame_bytes) {
  resyncing_ = false;
  std::memmove(buffer_.data(), buffer_.data() + frame_bytes, size_ - frame_bytes);
  size_ -= frame_bytes;
}

std::int64_t CounterExtender::Extend(std::uint32_t raw) {
  if (!started_) {
    value_ = static_cast<std::int32_t>(raw);
  } else if (has_last_) {
    // Modular difference, read as signed: a step of less than 2^31 either way.
    value_ += static_cast<std::int32_t>(raw - last_raw_);
  }
  started_ = true;
  has_last_ = true;
  last_raw_ = raw;
  return value_;
}

}  // namespace autochair::hw::serial
