#include "hw/serial/protocol.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <random>
#include <string_view>
#include <vector>

namespace autochair::hw::serial {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes ToBytes(const EncodedFrame& frame) { return Bytes(frame.view().begin(), frame.view().end()); }
Bytes Frame(const Message& m) { return ToBytes(Encode(m)); }

void Append(Bytes& to, const Bytes& from) { to.insert(to.end(), from.begin(), from.end()); }

std::vector<Message> DecodeAll(const Bytes& bytes, Decoder& decoder) {
  std::vector<Message> out;
  decoder.Feed(bytes, out);
  return out;
}

Message EncoderMsg(std::uint8_t seq, std::int32_t left, std::int32_t right) {
  return Message{seq, EncoderReport{1000u + seq, left, right}};
}

TEST(Crc16CcittFalseTest, MatchesTheStandardCheckValue) {
  constexpr std::string_view kCheck = "123456789";
  const Bytes bytes(kCheck.begin(), kCheck.end());
  EXPECT_EQ(Crc16CcittFalse(bytes), 0x29B1);
  EXPECT_EQ(Crc16CcittFalse({}), 0xFFFF);  // init value, no final xor
}

TEST(Crc16CcittFalseTest, CanBeComputedInPieces) {
  const Bytes bytes = {0x01, 0x07, 0x02, 0x32, 0xEC};
  const std::uint16_t whole = Crc16CcittFalse(bytes);
  const std::uint16_t head = Crc16CcittFalse({bytes.data(), 2});
  EXPECT_EQ(Crc16CcittFalse({bytes.data() + 2, 3}, head), whole);
}

// The worked examples of hw/README.md, byte for byte, so the document and the code cannot drift.
TEST(EncodeTest, CommandFrameMatchesTheDocumentedExample) {
  const Bytes expected = {0xA5, 0x5A, 0x01, 0x07, 0x02, 0x32, 0xEC, 0x45, 0xDB};
  EXPECT_EQ(Frame(Message{7, Command{50, -20}}), expected);
}

TEST(EncodeTest, EncoderFrameMatchesTheDocumentedExample) {
  const Bytes expected = {0xA5, 0x5A, 0x82, 0x2A, 0x0C, 0x40, 0xE2, 0x01, 0x00, 0xE8,
                          0x03, 0x00, 0x00, 0x18, 0xFC, 0xFF, 0xFF, 0x13, 0x0F};
  EXPECT_EQ(Frame(Message{0x2A, EncoderReport{123456, 1000, -1000}}), expected);
}

TEST(EncodeTest, ClampsDeflectionsTheBoardWouldReject) {
  Decoder decoder;
  const auto out = DecodeAll(Frame(Message{1, Command{127, -128}}), decoder);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(std::get<Command>(out[0].payload), (Command{100, -100}));
}

TEST(EncodeTest, FramesHaveTheDocumentedSizes) {
  EXPECT_EQ(Encode(Message{0, Command{}}).size, 9u);
  EXPECT_EQ(Encode(Message{0, BoardStatus{}}).size, 18u);
  EXPECT_EQ(Encode(Message{0, EncoderReport{}}).size, 19u);
  EXPECT_EQ(Encode(Message{0, FaultReport{}}).size, 10u);
}

TEST(DecoderTest, RoundTripsEveryFrameTypeAtItsLimits) {
  const std::vector<Message> messages = {
      {0, Command{100, -100}},
      {1, Command{-100, 100}},
      {2, Command{0, 0}},
      {3, BoardStatus{0xFFFFFFFFu, true, 5, 255, 0xFFFF, -100, 100}},
      {4, BoardStatus{0, false, 0, 0, 0, 0, 0}},
      {5, EncoderReport{0xFFFFFFFFu, std::numeric_limits<std::int32_t>::min(),
                        std::numeric_limits<std::int32_t>::max()}},
      {6, EncoderReport{42, -1, 1}},
      {7, FaultReport{1, 0xFFFF}},
      {255, FaultReport{0, 0}},
  };
  Bytes stream;
  for (const Message& m : messages) Append(stream, Frame(m));
  Decoder decoder;
  EXPECT_EQ(DecodeAll(stream, decoder), messages);
  EXPECT_EQ(decoder.stats().frames, messages.size());
  EXPECT_EQ(decoder.stats().errors(), 0u);
  EXPECT_EQ(decoder.stats().bytes_discarded, 0u);
  EXPECT_EQ(decoder.buffered_bytes(), 0u);
}

TEST(DecoderTest, AnyChunkingGivesTheSameMessages) {
  Bytes stream;
  std::vector<Message> messages;
  for (std::uint8_t i = 0; i < 20; ++i) {
    messages.push_back(EncoderMsg(i, i * 1000, -i * 1000));
    Append(stream, Frame(messages.back()));
  }
  for (std::size_t chunk = 1; chunk <= 23; ++chunk) {
    Decoder decoder;
    std::vector<Message> out;
    for (std::size_t at = 0; at < stream.size(); at += chunk) {
      const std::size_t n = std::min(chunk, stream.size() - at);
      decoder.Feed({stream.data() + at, n}, out);
    }
    EXPECT_EQ(out, messages) << "chunk " << chunk;
  }
}

TEST(DecoderTest, AFlippedBitLosesExactlyThatFrame) {
  const Message a = EncoderMsg(1, 10, 20), b = EncoderMsg(2, 11, 21), c = EncoderMsg(3, 12, 22);
  Bytes broken = Frame(b);
  broken[9] ^= 0x04;
  Bytes stream = Frame(a);
  Append(stream, broken);
  Append(stream, Frame(c));
  Decoder decoder;
  EXPECT_EQ(DecodeAll(stream, decoder), (std::vector<Message>{a, c}));
  EXPECT_EQ(decoder.stats().crc_errors, 1u);
  EXPECT_EQ(decoder.stats().errors(), 1u);
  EXPECT_EQ(decoder.stats().bytes_discarded, broken.size());
}

TEST(DecoderTest, AFlippedBitInTheCrcLosesExactlyThatFrame) {
  const Message a{1, Command{10, 0}}, b{2, Command{20, 0}}, c{3, Command{30, 0}};
  Bytes broken = Frame(b);
  broken.back() ^= 0x80;
  Bytes stream = Frame(a);
  Append(stream, broken);
  Append(stream, Frame(c));
  Decoder decoder;
  EXPECT_EQ(DecodeAll(stream, decoder), (std::vector<Message>{a, c}));
  EXPECT_EQ(decoder.stats().errors(), 1u);
}

// Bytes lost from the middle make the frame look longer than it is: the decoder must not let it
// swallow the start of the next frame.
TEST(DecoderTest, LostBytesLoseExactlyThatFrame) {
  const Message a = EncoderMsg(1, 10, 20), b = EncoderMsg(2, 11, 21), c = EncoderMsg(3, 12, 22);
  Bytes truncated = Frame(b);
  truncated.erase(truncated.begin() + 7, truncated.begin() + 10);
  Bytes stream = Frame(a);
  Append(stream, truncated);
  Append(stream, Frame(c));
  Decoder decoder;
  EXPECT_EQ(DecodeAll(stream, decoder), (std::vector<Message>{a, c}));
  EXPECT_EQ(decoder.stats().errors(), 1u);
  EXPECT_EQ(decoder.stats().bytes_discarded, truncated.size());
}

TEST(DecoderTest, ALostSyncByteLosesExactlyThatFrame) {
  const Message a{1, FaultReport{1, 2}}, b{2, FaultReport{3, 4}}, c{3, FaultReport{5, 6}};
  Bytes no_sync = Frame(b);
  no_sync.erase(no_sync.begin());
  Bytes stream = Frame(a);
  Append(stream, no_sync);
  Append(stream, Frame(c));
  Decoder decoder;
  EXPECT_EQ(DecodeAll(stream, decoder), (std::vector<Message>{a, c}));
  EXPECT_EQ(decoder.stats().garbage_runs, 1u);
  EXPECT_EQ(decoder.stats().errors(), 1u);
}

TEST(DecoderTest, InsertedGarbageIsSkippedAndCountedOnce) {
  const Message a{1, Command{1, 2}}, c{2, Command{3, 4}};
  const Bytes garbage = {0x00, 0xFF, 0x5A, 0x13, 0xA5, 0x00, 0x42};  // a lone SYNC0 too
  Bytes stream = Frame(a);
  Append(stream, garbage);
  Append(stream, Frame(c));
  Decoder decoder;
  EXPECT_EQ(DecodeAll(stream, decoder), (std::vector<Message>{a, c}));
  EXPECT_EQ(decoder.stats().garbage_runs, 1u);
  EXPECT_EQ(decoder.stats().errors(), 1u);
  EXPECT_EQ(decoder.stats().bytes_discarded, garbage.size());
}

// Garbage that looks like the start of a long frame must not hide the good frame behind it.
TEST(DecoderTest, AFalseFrameStartDoesNotSwallowTheNextFrame) {
  const Message a{1, Command{1, 2}}, c = EncoderMsg(2, 5, 6);
  Bytes stream = Frame(a);
  Append(stream, {0xA5, 0x5A, 0x82, 0x00, 0x0C, 0x01});  // an ENCODER header, then nothing
  Append(stream, Frame(c));
  Decoder decoder;
  EXPECT_EQ(DecodeAll(stream, decoder), (std::vector<Message>{a, c}));
  EXPECT_EQ(decoder.stats().crc_errors, 1u);
  EXPECT_EQ(decoder.stats().errors(), 1u);
}

TEST(DecoderTest, BytesBeforeTheFirstFrameAreNotAnError) {
  // The port may open in the middle of a frame.
  Bytes stream = Frame(EncoderMsg(1, 2, 3));
  stream.erase(stream.begin(), stream.begin() + 8);
  Append(stream, Frame(EncoderMsg(2, 3, 4)));
  Decoder decoder;
  EXPECT_EQ(DecodeAll(stream, decoder).size(), 1u);
  EXPECT_EQ(decoder.stats().errors(), 0u);
}

TEST(DecoderTest, RejectsALengthThatDoesNotFitTheTypeWithoutWaiting) {
  // A COMMAND claiming 3 payload bytes, with a valid CRC: still malformed.
  const Bytes payload = {1, 2, 3};
  Bytes stream = ToBytes(EncodeFrame(0x01, 9, payload));
  const Message next{10, Command{4, 5}};
  Append(stream, Frame(next));
  Decoder decoder;
  EXPECT_EQ(DecodeAll(stream, decoder), (std::vector<Message>{next}));
  EXPECT_EQ(decoder.stats().header_errors, 1u);
  EXPECT_EQ(decoder.stats().errors(), 1u);
}

TEST(DecoderTest, AnImpossibleLengthDoesNotStallTheStream) {
  // If the decoder waited for 200 bytes, the good frame would not come out of this feed.
  Bytes stream = {0xA5, 0x5A, 0x42, 0x00, 200};
  const Message next{1, Command{4, 5}};
  Append(stream, Frame(next));
  Decoder decoder;
  EXPECT_EQ(DecodeAll(stream, decoder), (std::vector<Message>{next}));
  EXPECT_EQ(decoder.stats().header_errors, 1u);
}

TEST(DecoderTest, SkipsFramesOfUnknownTypeWithoutError) {
  const Bytes payload = {9, 8, 7, 6};
  Bytes stream = ToBytes(EncodeFrame(0x42, 3, payload));
  const Message next{4, FaultReport{2, 77}};
  Append(stream, Frame(next));
  Decoder decoder;
  EXPECT_EQ(DecodeAll(stream, decoder), (std::vector<Message>{next}));
  EXPECT_EQ(decoder.stats().unknown_frames, 1u);
  EXPECT_EQ(decoder.stats().errors(), 0u);
}

TEST(DecoderTest, RejectsDeflectionsBeyondFullScale) {
  const Bytes payload = {101, 0};
  Bytes stream = ToBytes(EncodeFrame(0x01, 1, payload));
  const Message next{2, Command{-100, 0}};
  Append(stream, Frame(next));
  Decoder decoder;
  EXPECT_EQ(DecodeAll(stream, decoder), (std::vector<Message>{next}));
  EXPECT_EQ(decoder.stats().payload_errors, 1u);
  EXPECT_EQ(decoder.stats().errors(), 1u);
}

TEST(DecoderTest, ResetDropsAPartialFrame) {
  const Bytes frame = Frame(Message{1, Command{1, 1}});
  Decoder decoder;
  EXPECT_TRUE(DecodeAll({frame.begin(), frame.begin() + 6}, decoder).empty());
  EXPECT_EQ(decoder.buffered_bytes(), 6u);
  decoder.Reset();
  EXPECT_EQ(decoder.buffered_bytes(), 0u);
  EXPECT_TRUE(DecodeAll({frame.begin() + 6, frame.end()}, decoder).empty());
  EXPECT_EQ(DecodeAll(frame, decoder).size(), 1u);
}

// Random bytes: no crash, bounded memory, and anything decoded is a real frame of the input.
TEST(DecoderTest, RandomGarbageNeverYieldsAFrameThatIsNotInTheInput) {
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<std::size_t> chunk(1, 64);
  Bytes input(1 << 20);
  for (auto& b : input) b = static_cast<std::uint8_t>(byte(rng));
  // Make false frame starts common, so the header and CRC paths are exercised hard.
  for (std::size_t i = 0; i + 5 < input.size(); i += 97) {
    input[i] = kSync0;
    input[i + 1] = kSync1;
    input[i + 2] = static_cast<std::uint8_t>(0x80 + (i / 97) % 5);
    input[i + 4] = static_cast<std::uint8_t>(i % 18);
  }
  Decoder decoder;
  std::vector<Message> out;
  for (std::size_t at = 0; at < input.size();) {
    const std::size_t n = std::min(chunk(rng), input.size() - at);
    decoder.Feed({input.data() + at, n}, out);
    ASSERT_LE(decoder.buffered_bytes(), kMaxFrameBytes);
    at += n;
  }
  EXPECT_GT(decoder.stats().crc_errors + decoder.stats().header_errors, 1000u);
  EXPECT_EQ(decoder.stats().frames, out.size());
  for (const Message& m : out) {
    const Bytes frame = Frame(m);
    EXPECT_NE(std::search(input.begin(), input.end(), frame.begin(), frame.end()), input.end());
  }
}

// A long stream where many frames are damaged (flipped bit, lost bytes) and garbage is thrown in
// between: exactly the intact frames come out, in order.
TEST(DecoderTest, RecoversEveryIntactFrameOfADamagedStream) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> kind(0, 9);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<std::int32_t> ticks(-1000000, 1000000);
  Bytes stream;
  std::vector<Message> intact;
  int damaged = 0;
  for (int i = 0; i < 3000; ++i) {
    const auto seq = static_cast<std::uint8_t>(i);
    const Message m =
        (i % 3 == 0) ? Message{seq, Command{static_cast<std::int8_t>(i % 100), 0}}
        : (i % 3 == 1)
            ? Message{seq, EncoderReport{static_cast<std::uint32_t>(i), ticks(rng), ticks(rng)}}
            : Message{seq,
                      FaultReport{static_cast<std::uint8_t>(i % 6), static_cast<std::uint16_t>(i)}};
    Bytes frame = Frame(m);
    const int k = kind(rng);
    if (k == 0) {
      std::uniform_int_distribution<std::size_t> at(0, frame.size() * 8 - 1);
      const std::size_t bit = at(rng);
      frame[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
      ++damaged;
    } else if (k == 1) {
      std::uniform_int_distribution<std::size_t> at(0, frame.size() - 2);
      const std::size_t from = at(rng);
      frame.erase(frame.begin() + from, frame.begin() + from + 2);
      ++damaged;
    } else {
      intact.push_back(m);
    }
    if (kind(rng) == 0) {
      for (int g = 0; g < 5; ++g) stream.push_back(static_cast<std::uint8_t>(byte(rng)));
    }
    Append(stream, frame);
  }
  Decoder decoder;
  EXPECT_EQ(DecodeAll(stream, decoder), intact);
  EXPECT_GT(damaged, 300);
  EXPECT_GE(decoder.stats().errors(), 100u);
}

TEST(CounterExtenderTest, StartsAtTheSignedValue) {
  CounterExtender c;
  EXPECT_FALSE(c.started());
  EXPECT_EQ(c.Extend(0xFFFFFFFFu), -1);
  EXPECT_TRUE(c.started());
}

TEST(CounterExtenderTest, CarriesAcrossTheInt32WrapBothWays) {
  CounterExtender c;
  EXPECT_EQ(c.Extend(0x7FFFFFF0u), 0x7FFFFFF0);
  EXPECT_EQ(c.Extend(0x80000010u), 0x80000010LL);  // +32, past INT32_MAX
  EXPECT_EQ(c.Extend(0xFFFFFFFFu), 0xFFFFFFFFLL);
  EXPECT_EQ(c.Extend(0x00000005u), 0x100000005LL);  // past UINT32_MAX
  EXPECT_EQ(c.Extend(0xFFFFFFFBu), 0xFFFFFFFBLL);   // and back
  EXPECT_EQ(c.Extend(0x8FFFFFFBu), 0x8FFFFFFBLL);   // a big step back, still under 2^31
  EXPECT_EQ(c.Extend(0x7FFFFFF0u), 0x7FFFFFF0LL);   // back below INT32_MAX
}

TEST(CounterExtenderTest, RestartContinuesFromTheCurrentValue) {
  CounterExtender c;
  c.Extend(5000);
  c.Extend(6000);
  c.Restart();
  EXPECT_EQ(c.StepTo(10), 0);
  EXPECT_EQ(c.Extend(10),
            6000);  // the board rebooted: its counter restarted, the chair did not move
  EXPECT_EQ(c.Extend(110), 6100);
  EXPECT_EQ(c.StepTo(100), -10);
}

}  // namespace
}  // namespace autochair::hw::serial
