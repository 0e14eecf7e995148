#include "client.hpp"

#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstring>
#include <stdexcept>

namespace weldpath {

namespace proto = arcsym::firmware::protocol;

template <class M>
M Frame::as() const {
  M m;
  if (!proto::decode(payload.data(), payload.size(), m))
    throw std::runtime_error(std::string("malformed ") + proto::to_string(type) +
                             " from the server");
  return m;
}

template proto::HelloAck Frame::as<proto::HelloAck>() const;
template proto::Ack Frame::as<proto::Ack>() const;
template proto::Error Frame::as<proto::Error>() const;
template proto::StatusMessage Frame::as<proto::StatusMessage>() const;
template proto::AuthChallenge Frame::as<proto::AuthChallenge>() const;
template proto::CellText Frame::as<proto::CellText>() const;

void split_host_port(const std::string& text, std::string& host, std::uint16_t& port) {
  const auto colon = text.rfind(':');
  unsigned value = 0;
  const char* b = text.data() + (colon == std::string::npos ? 0 : colon + 1);
  const char* e = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(b, e, value);
  if (colon == std::string::npos || colon == 0 || ec != std::errc() || ptr != e || value == 0 ||
      value > 65535)
    throw std::runtime_error("--to '" + text + "': expected HOST:PORT, e.g. 127.0.0.1:5555");
  host = text.substr(0, colon);
  port = static_cast<std::uint16_t>(value);
}

std::string describe(const proto::Error& e) {
  return std::string(proto::to_string(e.code)) + ": " + e.text.data();
}

IntakeClient::IntakeClient(const std::string& host_port, int timeout_ms,
                           const std::string& key_file)
    : peer_(host_port) {
  std::string host;
  std::uint16_t port = 0;
  split_host_port(host_port, host, port);
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* res = nullptr;
  const std::string service = std::to_string(port);
  if (const int rc = ::getaddrinfo(host.c_str(), service.c_str(), &hints, &res); rc != 0)
    throw std::runtime_error("cannot resolve " + host + ": " + ::gai_strerror(rc));
  std::string why = "no address";
  for (addrinfo* a = res; a != nullptr && fd_ < 0; a = a->ai_next) {
    const int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) continue;
    // SO_SNDTIMEO bounds connect() too on Linux: a silent host fails in timeout_ms.
    timeval tv{timeout_ms / 1000, (timeout_ms % 1000) * 1000};
    ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
    if (::connect(fd, a->ai_addr, a->ai_addrlen) == 0) {
      fd_ = fd;
    } else {
      why = std::strerror(errno);
      ::close(fd);
    }
  }
  ::freeaddrinfo(res);
  if (fd_ < 0) throw std::runtime_error("cannot connect to " + host_port + ": " + why);
  if (!key_file.empty()) {
    try {
      authenticate(key_file);
    } catch (...) {
      ::close(fd_);
      fd_ = -1;
      throw;
    }
  }
}

void IntakeClient::authenticate(const std::string& key_file) {
  proto::IntakeKey key;
  char err[320];
  if (!proto::load_key_file(key_file.c_str(), key, err, sizeof err)) throw std::runtime_error(err);
  proto::AuthHello h;
  if (!proto::random_bytes(h.nonce.data(), h.nonce.size()))
    throw std::runtime_error("no random bytes for the key handshake");
  send(proto::MsgType::auth_hello, h);
  const Frame f = reply(5000);
  if (f.type == proto::MsgType::error) throw std::runtime_error(describe(f.as<proto::Error>()));
  if (f.type != proto::MsgType::auth_challenge)
    throw std::runtime_error(std::string("expected AUTH_CHALLENGE, got ") +
                             proto::to_string(f.type) +
                             " (does this weldctl have server.key_file set?)");
  const auto ch = f.as<proto::AuthChallenge>();
  const proto::Digest want =
      proto::auth_proof(key, proto::Role::server, h.nonce.data(), ch.nonce.data());
  if (!proto::equal_digests(want.data(), ch.proof.data(), want.size()))
    throw std::runtime_error("weldctl at " + peer_ + " does not prove the key in " + key_file +
                             ": wrong key, or not the weldctl you meant");
  proto::AuthProof p;
  p.proof = proto::auth_proof(key, proto::Role::client, h.nonce.data(), ch.nonce.data());
  send(proto::MsgType::auth_proof, p);
  session_ = proto::session_key(key, h.nonce.data(), ch.nonce.data());
  sealed_ = true;
  peer_seq_ = f.sequence + 1;
}

IntakeClient::~IntakeClient() {
  if (fd_ >= 0) ::close(fd_);
}

proto::HelloAck IntakeClient::hello(const std::string& name) {
  proto::Hello h;
  std::strncpy(h.client.data(), name.c_str(), h.client.size() - 1);
  send(proto::MsgType::hello, h);
  const Frame f = reply(5000);
  if (f.type == proto::MsgType::error) throw std::runtime_error(describe(f.as<proto::Error>()));
  if (f.type != proto::MsgType::hello_ack)
    throw std::runtime_error(std::string("expected HELLO_ACK, got ") + proto::to_string(f.type));
  return f.as<proto::HelloAck>();
}

void IntakeClient::send_u32(proto::MsgType type, std::uint32_t v) {
  std::uint8_t p[4];
  send_payload(type, p, proto::encode_u32(v, p, sizeof p));
}

void IntakeClient::send_payload(proto::MsgType type, const std::uint8_t* p, std::size_t n) {
  std::vector<std::uint8_t> frame(proto::kMaxFrame);
  const std::size_t len = sealed_
                              ? proto::seal_frame(session_, proto::Role::client, type, seq_++, p, n,
                                                  frame.data(), frame.size())
                              : proto::encode_frame(type, seq_++, p, n, frame.data(), frame.size());
  if (len == 0) throw std::runtime_error("message too long for a frame");
  send_frame(frame.data(), len);
}

void IntakeClient::send_frame(const std::uint8_t* frame, std::size_t len) {
  std::size_t off = 0;
  while (off < len) {
    const ssize_t s = ::send(fd_, frame + off, len - off, MSG_NOSIGNAL);
    if (s < 0 && errno == EINTR) continue;
    if (s <= 0)
      throw std::runtime_error("connection to " + peer_ + " lost: " + std::strerror(errno));
    off += static_cast<std::size_t>(s);
  }
}

bool IntakeClient::receive(Frame& f, int timeout_ms) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  for (;;) {
    const proto::Decoded d = proto::decode_frame(buf_.data(), buf_.size());
    if (d.status == proto::DecodeStatus::ok) {
      std::size_t n = d.header.length;
      if (sealed_) {
        // The server's frames are checked as it checks ours: its key, its order.
        if (!proto::open_frame(session_, proto::Role::server, d, n))
          throw std::runtime_error(std::string("a ") + proto::to_string(d.header.type) +
                                   " frame from " + peer_ + " fails its tag: tampered with");
        if (d.header.sequence != peer_seq_)
          throw std::runtime_error("frame from " + peer_ + " out of sequence (" +
                                   std::to_string(d.header.sequence) + ", expected " +
                                   std::to_string(peer_seq_) + "): replayed or reordered");
        ++peer_seq_;
      }
      f.type = d.header.type;
      f.sequence = d.header.sequence;
      f.payload.assign(d.payload, d.payload + n);
      buf_.erase(buf_.begin(), buf_.begin() + static_cast<long>(d.consumed));
      return true;
    }
    if (d.status != proto::DecodeStatus::need_more)
      throw std::runtime_error(std::string("bad frame from the server: ") +
                               proto::to_string(d.status));
    const long left = std::chrono::duration_cast<std::chrono::milliseconds>(
                          deadline - std::chrono::steady_clock::now())
                          .count();
    if (left <= 0) return false;
    pollfd p{fd_, POLLIN, 0};
    const int r = ::poll(&p, 1, static_cast<int>(left));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    std::uint8_t tmp[16384];
    const ssize_t got = ::recv(fd_, tmp, sizeof tmp, 0);
    if (got == 0) throw std::runtime_error("weldctl at " + peer_ + " closed the connection");
    if (got < 0) {
      if (errno == EINTR || errno == EAGAIN) continue;
      throw std::runtime_error("connection to " + peer_ + " lost: " + std::strerror(errno));
    }
    buf_.insert(buf_.end(), tmp, tmp + got);
  }
}

Frame IntakeClient::reply(int timeout_ms) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  Frame f;
  for (;;) {
    const long left = std::chrono::duration_cast<std::chrono::milliseconds>(
                          deadline - std::chrono::steady_clock::now())
                          .count();
    if (left <= 0 || !receive(f, static_cast<int>(left)))
      throw std::runtime_error("no answer from weldctl at " + peer_ + " within " +
                               std::to_string(timeout_ms) + " ms");
    if (f.type != proto::MsgType::telemetry) return f;
  }
}

}  // namespace weldpath
