// Fuzzes the serial board protocol decoder (hw/serial/protocol.h) with a byte stream from the
// board, as a port would deliver it. Checks beyond "no crash": the decoder's memory stays one
// frame, the chunking does not change what is decoded, and every decoded message re-encodes to
// a frame that decodes to the same message.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <vector>

#include "hw/serial/protocol.h"

using autochair::hw::serial::Decoder;
using autochair::hw::serial::Encode;
using autochair::hw::serial::kMaxFrameBytes;
using autochair::hw::serial::Message;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);

  Decoder whole;
  std::vector<Message> at_once;
  whole.Feed(bytes, at_once);
  if (whole.buffered_bytes() > kMaxFrameBytes) std::abort();
  if (whole.stats().frames != at_once.size()) std::abort();

  // The same bytes in chunks whose sizes come from the data itself (1..8 bytes).
  Decoder chunked;
  std::vector<Message> in_chunks;
  for (std::size_t at = 0; at < size;) {
    const std::size_t n = std::min<std::size_t>(size - at, 1 + data[at] % 8);
    chunked.Feed(bytes.subspan(at, n), in_chunks);
    if (chunked.buffered_bytes() > kMaxFrameBytes) std::abort();
    at += n;
  }
  if (in_chunks != at_once) std::abort();

  for (const Message& m : at_once) {
    Decoder again;
    std::vector<Message> out;
    again.Feed(Encode(m).view(), out);
    if (out.size() != 1 || out[0] != m) std::abort();
  }
  chunked.Reset();
  if (chunked.buffered_bytes() != 0) std::abort();
  return 0;
}
