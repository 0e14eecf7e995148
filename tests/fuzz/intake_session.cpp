// Fuzz harness: a whole client session against the real intake state machine (IntakeServer,
// with its PathValidator) over a socketpair, and a stand-in cycle stepped in between. The
// input is a script of steps (see below): well-formed frames with fuzzed payloads (so they get
// past the CRC to the message handlers), raw bytes, sequence gaps and cycle ticks. Checks:
// no crash or sanitizer report, every reply is a well-formed frame, and the ring never holds
// more than its capacity. Each input runs on fresh objects, so a crash reproduces alone.
#include <sys/socket.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <iterator>
#include <vector>

#include "intake_fuzz_support.hpp"

using namespace arcsym::fuzz;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Script in{data, size};
  WeldctlConfig config;
  config.controller.dt = 0.04;  // a coarse cycle, as the unit tests use: short dry runs
  IntakeRig rig(config);
  WeldPathRing* ring = rig.ring;
  SteppedCycle& cycle = rig.cycle;
  IntakeServer* server = rig.server;
  const int client = rig.client;
  std::vector<std::uint8_t> replies;
  std::uint32_t seq = 1;
  static std::uint8_t frame[kMaxFrame];

  // Steps: op u8 % 4, then
  //   0 frame: type u8 (index into kClientTypes), length u16, payload  (sequence: the next one)
  //   1 raw:   length u8, bytes
  //   2 seq:   u32, the next frame's sequence number
  //   3 ticks: u8, cycle ticks (each followed by a poll of the server)
  for (int step = 0; step < 256 && in.n > 0; ++step) {
    switch (in.u8() % 4) {
      case 0: {
        const MsgType t = kClientTypes[in.u8() % std::size(kClientTypes)];
        const std::uint16_t want = in.u16();
        const std::uint8_t* p = in.p;
        const std::size_t len = in.take(want < kMaxPayload ? want : kMaxPayload);
        const std::size_t k = encode_frame(t, seq++, p, len, frame, sizeof frame);
        [[maybe_unused]] const ssize_t s = ::send(client, frame, k, MSG_NOSIGNAL);
        break;
      }
      case 1: {
        const std::size_t want = in.u8() % 64 + 1u;
        const std::uint8_t* p = in.p;
        const std::size_t len = in.take(want);
        [[maybe_unused]] const ssize_t s = ::send(client, p, len, MSG_NOSIGNAL);
        break;
      }
      case 2:
        seq = in.u32();
        break;
      case 3: {
        const int ticks = in.u8() % 64 + 1;
        for (int k = 0; k < ticks; ++k) {
          cycle.tick();
          server->poll_once(0);
        }
        break;
      }
    }
    server->poll_once(0);
    drain_replies(client, replies);
    if (ring->size() > WeldPathRing::capacity()) std::abort();
  }
  return 0;
}
