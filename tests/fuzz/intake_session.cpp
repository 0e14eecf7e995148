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
#include <new>
#include <vector>

#include "arcsym/firmware/intake_server.hpp"

using namespace arcsym::firmware;
using namespace arcsym::firmware::protocol;

namespace {

// The cycle as the intake sees it (the contract in intake_server.hpp): commands from the
// mailbox, one ring sample per tick while running, statuses on the board.
struct SteppedCycle {
  WeldPathRing& ring;
  CommandMailbox& mailbox;
  StatusBoard& board;
  ControllerStatus s{};
  void tick() {
    CommandRequest c;
    if (mailbox.take(c)) {
      s.last_token = c.token;
      if (c.command == Command::start && s.state == ControllerState::idle) {
        s.state = ControllerState::running;
        s.last_stop = StopReason::none;
        s.path_index = 0;
        s.path_length = c.path_length;
      } else if (c.command == Command::stop && s.state == ControllerState::running) {
        end(StopReason::operator_stop);
      }
    }
    if (s.state == ControllerState::running) {
      RingSample r;
      if (!ring.pop(r)) {
        end(StopReason::path_underrun);
      } else {
        s.path_index = r.index + 1;
        if (r.last) end(StopReason::path_complete);
      }
    }
    board.publish(s);
  }
  void end(StopReason r) {
    s.last_stop = r;
    s.state = ControllerState::idle;
    ring.clear();
  }
};

// The script, read front to back (so seeds can be written by hand).
struct Script {
  const std::uint8_t* p;
  std::size_t n;
  std::uint8_t u8() { return n > 0 ? (--n, *p++) : 0; }
  std::uint16_t u16() { return static_cast<std::uint16_t>(u8() | (u8() << 8)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(u16() | (std::uint32_t{u16()} << 16)); }
  std::size_t take(std::size_t want) {  // at most `want` of the bytes left, from p
    const std::size_t k = want < n ? want : n;
    p += k;
    n -= k;
    return k;
  }
};

// Fresh objects for every input in storage kept across inputs: the ring and the server are
// ~1 MB, and mapping that anew each time would cost more than the session itself.
template <class T>
struct Reused {
  alignas(T) unsigned char bytes[sizeof(T)];
  T* obj = nullptr;
  template <class... A>
  T& make(A&... a) {
    obj = new (bytes) T(a...);
    return *obj;
  }
  void drop() { obj->~T(); }
};

constexpr MsgType kClientTypes[] = {MsgType::hello,
                                    MsgType::path_begin,
                                    MsgType::path_samples,
                                    MsgType::path_pipe_bride,
                                    MsgType::path_end,
                                    MsgType::start,
                                    MsgType::stop,
                                    MsgType::status_req,
                                    MsgType::telemetry_subscribe,
                                    MsgType::reset_fault};

// Reads what the server sent; every frame must decode.
void drain_replies(int fd, std::vector<std::uint8_t>& buf) {
  std::uint8_t tmp[8192];
  for (;;) {
    const ssize_t got = ::recv(fd, tmp, sizeof tmp, MSG_DONTWAIT);
    if (got <= 0) break;
    buf.insert(buf.end(), tmp, tmp + got);
  }
  std::size_t off = 0;
  for (;;) {
    const Decoded d = decode_frame(buf.data() + off, buf.size() - off);
    if (d.status == DecodeStatus::need_more) break;
    if (d.status != DecodeStatus::ok) std::abort();  // the server sent a malformed frame
    off += d.consumed;
  }
  buf.erase(buf.begin(), buf.begin() + static_cast<long>(off));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Script in{data, size};
  WeldctlConfig config;
  config.controller.dt = 0.04;  // a coarse cycle, as the unit tests use: short dry runs
  static Reused<WeldPathRing> ring_slot;
  static Reused<CommandMailbox> mailbox_slot;
  static Reused<StatusBoard> board_slot;
  static Reused<IntakeServer> server_slot;
  WeldPathRing* ring = &ring_slot.make();
  CommandMailbox* mailbox = &mailbox_slot.make();
  StatusBoard* board = &board_slot.make();
  SteppedCycle cycle{*ring, *mailbox, *board};
  for (int j = 0; j < 6; ++j) cycle.s.theta[static_cast<std::size_t>(j)] = config.home(j);
  cycle.s.state = ControllerState::idle;
  board->publish(cycle.s);
  IntakeServer* server = &server_slot.make(config, *ring, *mailbox, *board);

  int sv[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0, sv) != 0) std::abort();
  if (!server->adopt(sv[0])) std::abort();
  const int client = sv[1];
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
  ::close(client);  // the client goes away mid-session: the server must clean up
  for (int k = 0; k < 4; ++k) {
    server->poll_once(0);
    cycle.tick();
  }
  server_slot.drop();
  board_slot.drop();
  mailbox_slot.drop();
  ring_slot.drop();
  return 0;
}
