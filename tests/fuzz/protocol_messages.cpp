// Fuzz harness: every message decoder of the intake protocol (protocol_messages.cpp). The first
// byte picks the message, the rest is its payload. A payload a decoder accepts must survive
// encode -> decode unchanged in size (the decoders and encoders agree on the layout).
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "arcsym/firmware/protocol_messages.hpp"

using namespace arcsym::firmware::protocol;

namespace {

template <class M>
void round_trip(const std::uint8_t* p, std::size_t n) {
  static M m;  // PathSamples is ~4 KB: off the stack
  m = M{};
  if (!decode(p, n, m)) return;
  static std::uint8_t out[kMaxPayload];
  const std::size_t k = encode(m, out, sizeof out);
  if (k != n) std::abort();
  static M again;
  again = M{};
  if (!decode(out, k, again)) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t* p = data + 1;
  const std::size_t n = size - 1;
  switch (data[0] % 11) {
    case 0:
      round_trip<Hello>(p, n);
      break;
    case 1:
      round_trip<HelloAck>(p, n);
      break;
    case 2:
      round_trip<PathBegin>(p, n);
      break;
    case 3:
      round_trip<PathSamples>(p, n);
      break;
    case 4:
      round_trip<PathPipeBride>(p, n);
      break;
    case 5:
      round_trip<Token>(p, n);
      break;
    case 6:
      round_trip<Ack>(p, n);
      break;
    case 7:
      round_trip<Error>(p, n);
      break;
    case 8:
      round_trip<StatusMessage>(p, n);
      break;
    case 9: {
      std::uint32_t v = 0;
      if (decode_u32(p, n, v)) {
        std::uint8_t out[4];
        if (encode_u32(v, out, 4) != n) std::abort();
      }
      break;
    }
    case 10:
      round_trip<CellText>(p, n);
      break;
  }
  return 0;
}
