// IntakeServer, the guard: the key handshake, each frame's tag and sequence, and the limits that
// bound what one connection may take. Whatever fails here is logged and the connection dropped.
#include <sys/socket.h>
#include <unistd.h>

#include <cstdarg>
#include <cstdio>
#include <cstring>

#include "arcsym/firmware/intake_server.hpp"
#include "arcsym/firmware/protocol_wire.hpp"

namespace arcsym::firmware {

using namespace protocol;

namespace {

/// "a.b.c.d:port" of a client, for the log.
struct Peer {
  char text[32];
  Peer(std::uint32_t ip, std::uint16_t port) {
    std::snprintf(text, sizeof text, "%u.%u.%u.%u:%u", ip >> 24, (ip >> 16) & 255, (ip >> 8) & 255,
                  ip & 255, static_cast<unsigned>(port));
  }
};

/// A connection still in its handshake may be evicted for a newcomer once it is this old: long
/// enough for a real client's round trips, so that a flood of newcomers cannot evict one another
/// (and a real client among them) the moment each is accepted.
constexpr std::int64_t kEvictAfterMs = 100;

}  // namespace

void IntakeServer::log_line(const char* fmt, ...) {
  if (log_fd_ < 0) return;
  char line[320];
  int n = std::snprintf(line, sizeof line, "weldctl: intake: ");
  va_list ap;
  va_start(ap, fmt);
  const int m = std::vsnprintf(line + n, sizeof line - static_cast<std::size_t>(n) - 1, fmt, ap);
  va_end(ap);
  n += m > 0 ? m : 0;
  if (n > static_cast<int>(sizeof line) - 2) n = static_cast<int>(sizeof line) - 2;
  line[n++] = '\n';
  [[maybe_unused]] const ssize_t w = ::write(log_fd_, line, static_cast<std::size_t>(n));
}

void IntakeServer::refuse(std::size_t i, std::atomic<std::uint32_t>& counter, const char* fmt,
                          ...) {
  Client& c = clients_[i];
  if (c.fd < 0) return;
  counter.fetch_add(1, std::memory_order_relaxed);
  char why[240];
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(why, sizeof why, fmt, ap);
  va_end(ap);
  log_line("client %s: %s: connection dropped", Peer(c.peer_ip, c.peer_port).text, why);
  // What is queued (an ERROR saying why) goes first; then the unread input is drained, so that
  // closing does not answer with a reset that could discard that ERROR at the client.
  flush_client(c);
  ::shutdown(c.fd, SHUT_WR);
  std::uint8_t sink[4096];
  for (int k = 0; k < 4 && ::recv(c.fd, sink, sizeof sink, MSG_DONTWAIT) > 0; ++k) {
  }
  close_client(i);
}

IntakeServer::Client* IntakeServer::slot_for_newcomer() {
  std::size_t used = 0;
  Client* free_slot = nullptr;
  std::size_t oldest = kMaxClients;
  for (std::size_t k = 0; k < kMaxClients; ++k) {
    Client& c = clients_[k];
    if (c.fd < 0) {
      if (free_slot == nullptr) free_slot = &c;
      continue;
    }
    ++used;
    if (!c.hello && (oldest == kMaxClients || c.accepted_ms < clients_[oldest].accepted_ms))
      oldest = k;
  }
  if (used < limits_.max_clients && free_slot != nullptr) return free_slot;
  // Full: a connection that has not got through the handshake yields to the newcomer, so that
  // unauthenticated connections (an attack) cannot keep a real client out for long.
  if (oldest == kMaxClients || now_ms() - clients_[oldest].accepted_ms < kEvictAfterMs)
    return nullptr;
  refuse(oldest, refusals_.too_many,
         "all %u connections taken: the oldest one still in its handshake yields to a newcomer",
         static_cast<unsigned>(limits_.max_clients));
  return &clients_[oldest];
}

bool IntakeServer::oversize(std::size_t i, const std::uint8_t* data, std::size_t n) {
  if (n < kHeaderSize || std::memcmp(data, kMagic, sizeof kMagic) != 0) return false;
  Reader r(data + 10, 2);
  const std::size_t total = kHeaderSize + r.u16() + kCrcSize;
  if (total <= limits_.max_frame_bytes) return false;
  Client& c = clients_[i];
  if (c.auth != Auth::done) {
    // Unsealed, so the client can read why (after the handshake it could not: no tag).
    send_error(c, 0, ErrorCode::limit, kNoSample, "frame of %zu bytes exceeds %u", total,
               static_cast<unsigned>(limits_.max_frame_bytes));
  }
  refuse(i, refusals_.oversize, "frame of %zu bytes exceeds server.max_frame_bytes (%u)", total,
         static_cast<unsigned>(limits_.max_frame_bytes));
  return true;
}

bool IntakeServer::admit(std::size_t i, const Decoded& d, std::size_t& payload_len) {
  Client& c = clients_[i];
  if (c.auth == Auth::done) {
    // The tag first (a frame altered or sent without one), then the sequence (a whole frame of
    // this connection sent again, or out of order); a frame of another connection fails the tag.
    std::size_t n = 0;
    if (d.status != DecodeStatus::ok || !open_frame(c.session, Role::client, d, n)) {
      refuse(i, refusals_.bad_tag, "%s frame, sequence %u: %s", to_string(d.header.type),
             d.header.sequence,
             d.status != DecodeStatus::ok ? to_string(d.status)
                                          : "its tag does not check out (tampered, or not sealed "
                                            "with this connection's key)");
      return false;
    }
    if (d.header.sequence != c.expect_seq) {
      refuse(i, refusals_.bad_sequence, "%s frame, sequence %u, expected %u: replayed or reordered",
             to_string(d.header.type), d.header.sequence, c.expect_seq);
      return false;
    }
    payload_len = n;
    return true;
  }
  const char* hint = "this intake needs the key: weldpath --key FILE";
  if (c.auth == Auth::await_hello) {
    AuthHello m;
    if (d.status != DecodeStatus::ok || d.header.type != MsgType::auth_hello ||
        !decode(d.payload, d.header.length, m) || m.version != kAuthVersion) {
      send_error(c, d.header.sequence, ErrorCode::auth_required, kNoSample, "%s", hint);
      refuse(i, refusals_.unauthenticated, "%s before the key handshake",
             d.status == DecodeStatus::ok ? to_string(d.header.type) : to_string(d.status));
      return false;
    }
    c.nonce_c = m.nonce;
    AuthChallenge ch;
    if (!random_bytes(ch.nonce.data(), ch.nonce.size())) {
      refuse(i, refusals_.unauthenticated, "no random bytes for a nonce");
      return false;
    }
    c.nonce_s = ch.nonce;
    ch.proof = auth_proof(key_, Role::server, c.nonce_c.data(), c.nonce_s.data());
    const std::size_t pn = encode(ch, payload_.data(), payload_.size());
    send(c, MsgType::auth_challenge, payload_.data(), pn);
    c.auth = Auth::await_proof;
    c.expect_seq = d.header.sequence + 1;
    c.seq_known = true;
    return false;
  }
  // Auth::await_proof
  AuthProof m;
  if (d.status != DecodeStatus::ok || d.header.type != MsgType::auth_proof ||
      !decode(d.payload, d.header.length, m) || d.header.sequence != c.expect_seq) {
    send_error(c, d.header.sequence, ErrorCode::auth_required, kNoSample, "%s", hint);
    refuse(i, refusals_.unauthenticated, "%s instead of AUTH_PROOF",
           d.status == DecodeStatus::ok ? to_string(d.header.type) : to_string(d.status));
    return false;
  }
  const Digest want = auth_proof(key_, Role::client, c.nonce_c.data(), c.nonce_s.data());
  if (!equal_digests(want.data(), m.proof.data(), want.size())) {
    send_error(c, d.header.sequence, ErrorCode::auth_failed, kNoSample,
               "wrong key: the client's proof does not match this intake's key");
    refuse(i, refusals_.bad_proof, "wrong key (AUTH_PROOF does not match)");
    return false;
  }
  c.session = session_key(key_, c.nonce_c.data(), c.nonce_s.data());
  c.auth = Auth::done;
  c.expect_seq = d.header.sequence + 1;
  return false;
}

void IntakeServer::check_limits(std::int64_t now) {
  const IntakeLimits& l = limits_;
  for (std::size_t i = 0; i < kMaxClients; ++i) {
    Client& c = clients_[i];
    if (c.fd < 0) continue;
    if (!c.hello && now - c.accepted_ms > l.handshake_timeout_ms) {
      refuse(i, refusals_.handshake_timeout, "no %s within server.handshake_timeout_ms (%u)",
             key_.set ? "key handshake and HELLO" : "HELLO",
             static_cast<unsigned>(l.handshake_timeout_ms));
      continue;
    }
    // A deferred client is not read on purpose (flow control): its clocks do not run.
    if (c.deferred) continue;
    if (c.partial_since_ms >= 0 && now - c.partial_since_ms > l.frame_timeout_ms) {
      refuse(i, refusals_.trickle,
             "%zu bytes of a frame not finished within "
             "server.frame_timeout_ms (%u)",
             c.rx_len, static_cast<unsigned>(l.frame_timeout_ms));
      continue;
    }
    if (c.telemetry_ms == 0 && now - c.last_frame_ms > l.idle_timeout_ms) {
      refuse(i, refusals_.idle, "no frame within server.idle_timeout_ms (%u)",
             static_cast<unsigned>(l.idle_timeout_ms));
      continue;
    }
    if (c.tx_len > 0 && now - c.tx_progress_ms > l.send_timeout_ms) {
      refuse(i, refusals_.not_reading,
             "%zu bytes of replies not taken within "
             "server.send_timeout_ms (%u)",
             c.tx_len, static_cast<unsigned>(l.send_timeout_ms));
      continue;
    }
  }
}

}  // namespace arcsym::firmware
