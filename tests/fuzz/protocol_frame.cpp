// Fuzz harness: the intake's frame decoder (protocol.cpp) on arbitrary bytes, as a reader
// consumes a TCP stream: frame after frame from the front of the buffer. Checks the decoder's
// contract: every error makes progress, nothing is consumed beyond the input, an ok frame's
// payload lies inside it, and an ok frame re-encodes to the same bytes.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "arcsym/firmware/protocol.hpp"

using namespace arcsym::firmware::protocol;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::size_t off = 0;
  while (off < size) {
    const Decoded d = decode_frame(data + off, size - off);
    if (d.status == DecodeStatus::need_more) {
      if (d.consumed != 0) std::abort();
      break;
    }
    if (d.consumed == 0 || d.consumed > size - off) std::abort();
    if (d.status == DecodeStatus::ok) {
      if (d.header.length > kMaxPayload || !is_known_type(static_cast<std::uint8_t>(d.header.type)))
        std::abort();
      if (d.payload < data + off || d.payload + d.header.length > data + off + d.consumed)
        std::abort();
      static std::uint8_t again[kMaxFrame];
      const std::size_t n = encode_frame(d.header.type, d.header.sequence, d.payload,
                                         d.header.length, again, sizeof again);
      if (n != d.consumed || std::memcmp(again, data + off, n) != 0) std::abort();
    }
    off += d.consumed;
  }
  return 0;
}
