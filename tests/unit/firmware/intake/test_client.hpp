// A blocking test client for the intake server: raw frames in and out, so tests can also send
// the malformed ones a real client never would.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <vector>

#include "arcsym/firmware/protocol_auth.hpp"
#include "arcsym/firmware/protocol_messages.hpp"

namespace arcsym::firmware::testing {

struct Frame {
  protocol::MsgType type = protocol::MsgType::error;
  std::uint32_t sequence = 0;
  std::vector<std::uint8_t> payload;
};

class TestClient {
 public:
  /// rcvbuf > 0: the socket's receive buffer (small: a client whose buffer fills fast).
  explicit TestClient(std::uint16_t port, int rcvbuf = 0) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    if (rcvbuf > 0) ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    ::inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
    connected_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  }
  ~TestClient() { ::close(fd_); }
  bool connected() const { return connected_; }

  void raw(const std::uint8_t* p, std::size_t n) {
    while (n > 0) {
      const ssize_t s = ::send(fd_, p, n, MSG_NOSIGNAL);
      if (s <= 0) return;
      p += s;
      n -= static_cast<std::size_t>(s);
    }
  }

  /// A well-formed frame with the next sequence number.
  template <class M>
  void send(protocol::MsgType type, const M& m) {
    std::uint8_t payload[protocol::kMaxPayload];
    send_payload(type, payload, protocol::encode(m, payload, sizeof payload));
  }
  void send_u32(protocol::MsgType type, std::uint32_t v) {
    std::uint8_t payload[4];
    send_payload(type, payload, protocol::encode_u32(v, payload, 4));
  }
  void send_payload(protocol::MsgType type, const std::uint8_t* payload, std::size_t n) {
    const std::vector<std::uint8_t> f = frame(type, payload, n);
    raw(f.data(), f.size());
  }
  /// The next frame's bytes (sealed once authenticated), taking its sequence number, unsent.
  std::vector<std::uint8_t> frame(protocol::MsgType type, const std::uint8_t* payload,
                                  std::size_t n) {
    std::vector<std::uint8_t> f(protocol::kMaxFrame);
    const std::uint32_t seq = seq_++;
    f.resize(sealed_ ? protocol::seal_frame(session_, protocol::Role::client, type, seq, payload, n,
                                            f.data(), f.size())
                     : protocol::encode_frame(type, seq, payload, n, f.data(), f.size()));
    return f;
  }
  /// An unsealed frame with the next sequence number, even once authenticated.
  void send_plain(protocol::MsgType type, const std::uint8_t* payload, std::size_t n) {
    std::uint8_t f[protocol::kMaxFrame];
    raw(f, protocol::encode_frame(type, seq_++, payload, n, f, sizeof f));
  }

  /// The key handshake. False when the server does not prove `key` (then, if
  /// `prove_anyway`, the client still sends its proof, to see the server refuse it).
  bool authenticate(const protocol::IntakeKey& key, bool prove_anyway = false) {
    protocol::AuthHello h;
    if (!protocol::random_bytes(h.nonce.data(), h.nonce.size())) return false;
    send(protocol::MsgType::auth_hello, h);
    protocol::AuthChallenge ch;
    if (!expect(protocol::MsgType::auth_challenge, ch)) return false;
    const protocol::Digest want =
        protocol::auth_proof(key, protocol::Role::server, h.nonce.data(), ch.nonce.data());
    const bool server_ok = protocol::equal_digests(want.data(), ch.proof.data(), want.size());
    if (!server_ok && !prove_anyway) return false;
    protocol::AuthProof p;
    p.proof = protocol::auth_proof(key, protocol::Role::client, h.nonce.data(), ch.nonce.data());
    send(protocol::MsgType::auth_proof, p);
    if (!server_ok) return false;
    session_ = protocol::session_key(key, h.nonce.data(), ch.nonce.data());
    sealed_ = true;
    return true;
  }

  /// Waits until the server closes the connection (what it sends meanwhile is read and
  /// dropped); false if it is still open after timeout_ms.
  bool wait_closed(int timeout_ms) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    for (;;) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                            deadline - std::chrono::steady_clock::now())
                            .count();
      if (left <= 0) return false;
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left)) <= 0) continue;
      std::uint8_t tmp[8192];
      const ssize_t got = ::recv(fd_, tmp, sizeof tmp, 0);
      if (got <= 0) return true;
    }
  }
  int fd() const { return fd_; }
  std::uint32_t next_sequence() const { return seq_; }
  void skip_sequence() { ++seq_; }

  /// The next frame, skipping TELEMETRY unless asked for; false on timeout.
  bool receive(Frame& f, int timeout_ms = 5000, bool want_telemetry = false) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    for (;;) {
      const protocol::Decoded d = protocol::decode_frame(buf_.data(), buf_.size());
      if (d.status == protocol::DecodeStatus::ok) {
        std::size_t n = d.header.length;
        if (sealed_ && !protocol::open_frame(session_, protocol::Role::server, d, n)) return false;
        f.type = d.header.type;
        f.sequence = d.header.sequence;
        f.payload.assign(d.payload, d.payload + n);
        buf_.erase(buf_.begin(), buf_.begin() + static_cast<long>(d.consumed));
        if (f.type == protocol::MsgType::telemetry && !want_telemetry) continue;
        return true;
      }
      if (d.status != protocol::DecodeStatus::need_more) return false;  // server sent garbage
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                            deadline - std::chrono::steady_clock::now())
                            .count();
      if (left <= 0) return false;
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left)) <= 0) return false;
      std::uint8_t tmp[8192];
      const ssize_t got = ::recv(fd_, tmp, sizeof tmp, 0);
      if (got <= 0) return false;
      buf_.insert(buf_.end(), tmp, tmp + got);
    }
  }

  /// The next frame must be of `type`; decodes it into m.
  template <class M>
  bool expect(protocol::MsgType type, M& m, int timeout_ms = 5000) {
    Frame f;
    if (!receive(f, timeout_ms) || f.type != type) {
      last_ = f;
      return false;
    }
    last_ = f;
    return protocol::decode(f.payload.data(), f.payload.size(), m);
  }
  const Frame& last() const { return last_; }

 private:
  int fd_ = -1;
  bool connected_ = false;
  std::uint32_t seq_ = 1;
  bool sealed_ = false;
  protocol::HmacKey session_;
  std::vector<std::uint8_t> buf_;
  Frame last_;
};

}  // namespace arcsym::firmware::testing
