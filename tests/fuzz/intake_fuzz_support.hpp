// Shared by the intake harnesses (intake_session, intake_keyed_session): the cycle as the
// intake sees it, the script reader, storage reused across inputs, and the reply check.
#pragma once

#include <sys/socket.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <new>
#include <vector>

#include "arcsym/firmware/intake_server.hpp"

namespace arcsym::fuzz {

using namespace arcsym::firmware;
using namespace arcsym::firmware::protocol;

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

inline constexpr MsgType kClientTypes[] = {MsgType::hello,
                                           MsgType::path_begin,
                                           MsgType::path_samples,
                                           MsgType::path_pipe_bride,
                                           MsgType::path_end,
                                           MsgType::start,
                                           MsgType::stop,
                                           MsgType::status_req,
                                           MsgType::telemetry_subscribe,
                                           MsgType::reset_fault,
                                           MsgType::cell_req};

// Reads what the server sent; every frame must decode, and each goes to `on_frame`. False when
// the server closed.
template <class OnFrame>
bool drain_replies(int fd, std::vector<std::uint8_t>& buf, OnFrame on_frame) {
  std::uint8_t tmp[8192];
  bool open = true;
  for (;;) {
    const ssize_t got = ::recv(fd, tmp, sizeof tmp, MSG_DONTWAIT);
    if (got == 0) open = false;
    if (got <= 0) break;
    buf.insert(buf.end(), tmp, tmp + got);
  }
  std::size_t off = 0;
  for (;;) {
    const Decoded d = decode_frame(buf.data() + off, buf.size() - off);
    if (d.status == DecodeStatus::need_more) break;
    if (d.status != DecodeStatus::ok) std::abort();  // the server sent a malformed frame
    on_frame(d);
    off += d.consumed;
  }
  buf.erase(buf.begin(), buf.begin() + static_cast<long>(off));
  return open;
}

inline bool drain_replies(int fd, std::vector<std::uint8_t>& buf) {
  return drain_replies(fd, buf, [](const Decoded&) {});
}

// One input's intake: ring, mailbox, board and server made fresh in storage kept across inputs,
// the stepped cycle idle at the configuration's home, and a client socket the server adopted.
// The end of the input closes the client mid-session (the server must clean up), lets server
// and cycle run a little, and takes the objects down.
struct IntakeRig {
  static inline Reused<WeldPathRing> ring_slot;
  static inline Reused<CommandMailbox> mailbox_slot;
  static inline Reused<StatusBoard> board_slot;
  static inline Reused<IntakeServer> server_slot;
  WeldPathRing* ring = &ring_slot.make();
  CommandMailbox* mailbox = &mailbox_slot.make();
  StatusBoard* board = &board_slot.make();
  SteppedCycle cycle{*ring, *mailbox, *board};
  IntakeServer* server = nullptr;
  int client = -1;

  explicit IntakeRig(const WeldctlConfig& config) {
    for (int j = 0; j < 6; ++j) cycle.s.theta[static_cast<std::size_t>(j)] = config.cell.home(j);
    cycle.s.state = ControllerState::idle;
    board->publish(cycle.s);
    server = &server_slot.make(config, *ring, *mailbox, *board);
    int sv[2];
    if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0, sv) != 0) std::abort();
    if (!server->adopt(sv[0])) std::abort();
    client = sv[1];
  }
  ~IntakeRig() {
    ::close(client);
    for (int k = 0; k < 4; ++k) {
      server->poll_once(0);
      cycle.tick();
    }
    server_slot.drop();
    board_slot.drop();
    mailbox_slot.drop();
    ring_slot.drop();
  }
  IntakeRig(const IntakeRig&) = delete;
  IntakeRig& operator=(const IntakeRig&) = delete;
};

}  // namespace arcsym::fuzz
