// IntakeServer, the socket side: listen, accept into fixed slots, read frames, write replies.
#include "arcsym/firmware/intake_server.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>
#include <cerrno>
#include <cstdarg>
#include <cstdio>
#include <cstring>

#include "arcsym/hal/clock.hpp"

namespace arcsym::firmware {

using namespace protocol;

namespace {

/// Connections the kernel queues for accept(): a burst of them (an attack, or many clients at
/// once) waits here instead of in SYN retries, and is accepted or turned away in a few polls.
constexpr int kBacklog = 64;
/// The kernel's send buffer per connection: bounds what a client that reads nothing holds.
constexpr int kSocketSendBuffer = 64 * 1024;

}  // namespace

IntakeServer::IntakeServer(const WeldctlConfig& config, WeldPathRing& ring, CommandMailbox& mailbox,
                           const StatusBoard& status)
    : config_port_(config.listen_port),
      key_(config.intake_key),
      limits_(config.intake_limits),
      dt_(config.controller.dt),
      cell_(cell_identity(config.cell)),
      ring_(ring),
      mailbox_(mailbox),
      board_(status),
      validator_(config) {
  std::snprintf(address_.data(), address_.size(), "%s", config.listen_address.c_str());
  HelloAck& a = hello_ack_;
  a.cycle_s = dt_;
  a.ring_capacity = static_cast<std::uint32_t>(WeldPathRing::capacity());
  a.strategy = static_cast<std::uint8_t>(config.controller.strategy);
  a.cell_name = cell_.name;
  a.cell_digest = cell_.digest;
  for (int j = 0; j < 6; ++j) {
    const auto u = static_cast<std::size_t>(j);
    a.joint_min[u] = config.cell.model.limits.min(j);
    a.joint_max[u] = config.cell.model.limits.max(j);
    a.max_velocity[u] = config.supervision.max_velocity(j);
    a.max_acceleration[u] = config.supervision.max_acceleration(j);
  }
  a.limit_margin = config.supervision.limit_margin_rad;
  a.max_position_jump = config.supervision.max_position_jump_m;
  a.max_axis_jump = config.supervision.max_axis_jump_rad;
  for (int r = 0; r < 3; ++r) {
    a.placement_p[static_cast<std::size_t>(r)] = config.placement.p(r);
    for (int c = 0; c < 3; ++c)
      a.placement_R[static_cast<std::size_t>(3 * r + c)] = config.placement.R(r, c);
  }
}

IntakeServer::~IntakeServer() {
  for (std::size_t i = 0; i < kMaxClients; ++i) close_client(i);
  if (listen_fd_ >= 0) ::close(listen_fd_);
}

bool IntakeServer::listen(char* error, std::size_t n) {
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(config_port_);
  if (::inet_pton(AF_INET, address_.data(), &addr.sin_addr) != 1) {
    std::snprintf(error, n, "listen address '%s' is not an IPv4 address", address_.data());
    return false;
  }
  listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (listen_fd_ < 0) {
    std::snprintf(error, n, "socket: %s", std::strerror(errno));
    return false;
  }
  const int one = 1;
  ::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (::bind(listen_fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0 ||
      ::listen(listen_fd_, kBacklog) != 0) {
    std::snprintf(error, n, "cannot listen on %s:%u: %s", address_.data(),
                  static_cast<unsigned>(config_port_), std::strerror(errno));
    ::close(listen_fd_);
    listen_fd_ = -1;
    return false;
  }
  socklen_t len = sizeof addr;
  ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&addr), &len);
  port_ = ntohs(addr.sin_port);
  return true;
}

std::int64_t IntakeServer::now_ms() {
  return hal::monotonic_now_ns() / 1'000'000;
}

void IntakeServer::run(const std::atomic<bool>& quit) {
  while (!quit.load(std::memory_order_relaxed)) {
    // A generated path refills the ring as fast as the cycle drains it, not once per poll.
    const bool refill = kind_ == PathKind::pipe_bride && !input_done_ &&
                        intake_ != IntakeState::rejected && ring_.free_slots() > 0;
    poll_once(refill ? 1 : kPollMs);
  }
}

void IntakeServer::poll_once(int timeout_ms) {
  std::array<pollfd, kMaxClients + 1> fds{};
  std::array<std::size_t, kMaxClients + 1> slot{};
  nfds_t n = 0;
  if (listen_fd_ >= 0) fds[n++] = {listen_fd_, POLLIN, 0};
  for (std::size_t i = 0; i < kMaxClients; ++i) {
    Client& c = clients_[i];
    if (c.fd < 0) continue;
    // A deferred client is not read: TCP's own window then holds the sender back.
    const short ev = static_cast<short>((c.deferred ? 0 : POLLIN) | (c.tx_len > 0 ? POLLOUT : 0));
    slot[n] = i;
    fds[n++] = {c.fd, ev, 0};
  }
  ::poll(fds.data(), n, timeout_ms);
  for (nfds_t k = 0; k < n; ++k) {
    if (fds[k].fd == listen_fd_) {
      if (fds[k].revents & POLLIN) accept_clients();
      continue;
    }
    const std::size_t i = slot[k];
    if (clients_[i].fd != fds[k].fd) continue;
    if (fds[k].revents & POLLOUT) flush_client(clients_[i]);
    // A peer gone while its frame waits for ring space: nothing more will come from it.
    if ((fds[k].revents & (POLLHUP | POLLERR)) && clients_[i].deferred) {
      close_client(i);
      continue;
    }
    if (fds[k].revents & (POLLIN | POLLHUP | POLLERR)) read_client(i);
  }
  watch_run();
  generate();
  // Deferred frames retry once the cycle has made room.
  for (std::size_t i = 0; i < kMaxClients; ++i)
    if (clients_[i].fd >= 0 && clients_[i].deferred) process_rx(i);
  const std::int64_t now = now_ms();
  check_limits(now);
  for (Client& c : clients_) {
    if (c.fd < 0 || c.telemetry_ms == 0 || now < c.next_telemetry_ms) continue;
    c.next_telemetry_ms = now + c.telemetry_ms;
    send_status(c, MsgType::telemetry, true);
  }
  for (std::size_t i = 0; i < kMaxClients; ++i)
    if (clients_[i].fd >= 0 && clients_[i].tx_len > 0) flush_client(clients_[i]);
}

void IntakeServer::accept_clients() {
  for (std::size_t tries = 0; tries <= kMaxClients; ++tries) {
    sockaddr_in peer{};
    socklen_t plen = sizeof peer;
    const int fd = ::accept4(listen_fd_, reinterpret_cast<sockaddr*>(&peer), &plen,
                             SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) return;
    const int one = 1;
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    ::setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &kSocketSendBuffer, sizeof kSocketSendBuffer);
    adopt(fd, ntohl(peer.sin_addr.s_addr), ntohs(peer.sin_port));
  }
}

bool IntakeServer::adopt(int fd, std::uint32_t peer_ip, std::uint16_t peer_port) {
  Client* free_slot = slot_for_newcomer();
  if (free_slot == nullptr) {
    // Tell the newcomer why, best effort, without a slot for it.
    refusals_.too_many.fetch_add(1, std::memory_order_relaxed);
    const Error e = make_error(0, ErrorCode::busy, kNoSample, "too many clients (%u)",
                               static_cast<unsigned>(limits_.max_clients));
    const std::size_t pn = encode(e, payload_.data(), payload_.size());
    const std::size_t fn =
        encode_frame(MsgType::error, 0, payload_.data(), pn, frame_.data(), frame_.size());
    [[maybe_unused]] const ssize_t sent = ::send(fd, frame_.data(), fn, MSG_NOSIGNAL);
    ::close(fd);
    return false;
  }
  *free_slot = Client{};
  free_slot->fd = fd;
  free_slot->auth = key_.set ? Auth::await_hello : Auth::open;
  free_slot->peer_ip = peer_ip;
  free_slot->peer_port = peer_port;
  free_slot->accepted_ms = free_slot->last_frame_ms = free_slot->tx_progress_ms = now_ms();
  return true;
}

void IntakeServer::close_client(std::size_t i) {
  Client& c = clients_[i];
  if (c.fd < 0) return;
  ::close(c.fd);
  c.fd = -1;
  c.rx_len = c.tx_len = 0;
  c.deferred = false;
  const int slot = static_cast<int>(i);
  if (run_client_ == slot) run_client_ = -1;
  if (owner_ == slot) {
    owner_ = -1;
    if (!run_active_) {
      drop_path();  // a path nobody can start any more
    } else if (kind_ == PathKind::samples && !input_done_) {
      stop_pending_ = true;  // the rest of the path will never come: stop before an underrun
      stop_reason_ = StopReason::host_lost;
      intake_ = IntakeState::rejected;
    }
  }
}

void IntakeServer::read_client(std::size_t i) {
  Client& c = clients_[i];
  if (c.rx_len < c.rx.size()) {
    const ssize_t got = ::recv(c.fd, c.rx.data() + c.rx_len, c.rx.size() - c.rx_len, 0);
    if (got == 0 || (got < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) {
      close_client(i);
      return;
    }
    if (got > 0) c.rx_len += static_cast<std::size_t>(got);
  }
  process_rx(i);
}

void IntakeServer::process_rx(std::size_t i) {
  Client& c = clients_[i];
  c.deferred = false;
  std::size_t off = 0;
  // Each pass consumes at least one byte or stops: bounded by the buffer size.
  while (c.fd >= 0 && off < c.rx_len) {
    if (oversize(i, c.rx.data() + off, c.rx_len - off)) return;
    const Decoded d = decode_frame(c.rx.data() + off, c.rx_len - off);
    if (d.status == DecodeStatus::need_more) break;
    std::size_t payload_len = d.header.length;
    if (c.auth != Auth::open) {
      // With a key nothing is forgiven: admit() answers the handshake or drops the connection.
      if (!admit(i, d, payload_len)) {
        if (c.fd < 0) return;
        off += d.consumed;
        c.last_frame_ms = now_ms();
        c.partial_since_ms = -1;
        continue;
      }
    } else if (d.status != DecodeStatus::ok) {
      const ErrorCode code = d.status == DecodeStatus::bad_version    ? ErrorCode::bad_version
                             : d.status == DecodeStatus::unknown_type ? ErrorCode::unknown_type
                                                                      : ErrorCode::bad_frame;
      const bool header = d.status != DecodeStatus::bad_magic;
      send_error(c, header ? d.header.sequence : 0, code, kNoSample, "%s%s", to_string(d.status),
                 d.status == DecodeStatus::bad_version ? " (server speaks version 1)" : "");
      off += d.consumed;
      continue;
    } else if (c.seq_known && d.header.sequence != c.expect_seq) {
      send_error(c, d.header.sequence, ErrorCode::bad_sequence, kNoSample,
                 "sequence %u, expected %u: frame ignored", d.header.sequence, c.expect_seq);
      // Resynchronise so that one lost number does not refuse everything after it.
      c.expect_seq = d.header.sequence + 1;
      off += d.consumed;
      continue;
    }
    FrameHeader h = d.header;
    h.length = static_cast<std::uint16_t>(payload_len);
    if (!handle(i, h, d.payload)) {
      c.deferred = true;  // retried from poll_once() when the ring has room
      break;
    }
    if (c.fd < 0) return;
    c.seq_known = true;
    c.expect_seq = d.header.sequence + 1;
    c.last_frame_ms = now_ms();
    c.partial_since_ms = -1;
    off += d.consumed;
  }
  if (c.fd < 0) return;
  if (off > 0) {
    std::memmove(c.rx.data(), c.rx.data() + off, c.rx_len - off);
    c.rx_len -= off;
  }
  // Bytes of a frame not yet whole: the clock of server.frame_timeout_ms runs from now.
  if (c.rx_len > 0 && c.partial_since_ms < 0) c.partial_since_ms = now_ms();
}

void IntakeServer::flush_client(Client& c) {
  if (c.fd < 0 || c.tx_len == 0) return;
  const ssize_t sent = ::send(c.fd, c.tx.data(), c.tx_len, MSG_NOSIGNAL | MSG_DONTWAIT);
  if (sent <= 0) return;  // a broken connection shows up on the next read
  c.tx_progress_ms = now_ms();
  const auto s = static_cast<std::size_t>(sent);
  std::memmove(c.tx.data(), c.tx.data() + s, c.tx_len - s);
  c.tx_len -= s;
}

bool IntakeServer::send(Client& c, MsgType type, const std::uint8_t* payload, std::size_t n,
                        bool droppable) {
  if (c.fd < 0 || c.shut) return false;
  const bool sealed = c.auth == Auth::done;
  const std::size_t need = kHeaderSize + n + (sealed ? kMacSize : 0) + kCrcSize;
  if (c.tx.size() - c.tx_len < need) flush_client(c);
  if (c.tx.size() - c.tx_len < need) {
    // A client that does not read its replies: telemetry can wait, anything else cannot be
    // lost silently, so the connection goes (the next read sees it closed).
    if (!droppable) {
      refusals_.not_reading.fetch_add(1, std::memory_order_relaxed);
      log_line("client %u.%u.%u.%u:%u reads no replies (send buffer full): connection dropped",
               c.peer_ip >> 24, (c.peer_ip >> 16) & 255, (c.peer_ip >> 8) & 255, c.peer_ip & 255,
               c.peer_port);
      ::shutdown(c.fd, SHUT_RDWR);
      c.shut = true;
    }
    return false;
  }
  if (c.tx_len == 0) c.tx_progress_ms = now_ms();  // the wait for this client to read starts
  std::uint8_t* out = c.tx.data() + c.tx_len;
  const std::size_t cap = c.tx.size() - c.tx_len;
  const std::size_t f =
      sealed ? seal_frame(c.session, Role::server, type, c.out_seq, payload, n, out, cap)
             : encode_frame(type, c.out_seq, payload, n, out, cap);
  if (f == 0) return false;
  ++c.out_seq;
  c.tx_len += f;
  return true;
}

void IntakeServer::send_error(Client& c, std::uint32_t seq, ErrorCode code, std::uint32_t sample,
                              const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  const Error e = make_error_v(seq, code, sample, fmt, ap);
  va_end(ap);
  const std::size_t pn = encode(e, payload_.data(), payload_.size());
  send(c, MsgType::error, payload_.data(), pn);
}

void IntakeServer::send_ack(Client& c, std::uint32_t seq) {
  const Ack a{seq, credit(), validator_.validated()};
  const std::size_t pn = encode(a, payload_.data(), payload_.size());
  send(c, MsgType::ack, payload_.data(), pn);
}

void IntakeServer::send_status(Client& c, MsgType type, bool droppable) {
  const StatusMessage m = status_message();
  const std::size_t pn = encode(m, payload_.data(), payload_.size());
  send(c, type, payload_.data(), pn, droppable);
}

ControllerStatus IntakeServer::read_status() const {
  ControllerStatus s;
  if (!board_.read(s)) s.state = ControllerState::boot;  // never consistent: treat as not ready
  return s;
}

StatusMessage IntakeServer::status_message() const {
  StatusMessage m;
  m.status = read_status();
  m.intake = intake_;
  m.validated = validator_.validated();
  m.credit = credit();
  m.token = client_token_;
  return m;
}

}  // namespace arcsym::firmware
