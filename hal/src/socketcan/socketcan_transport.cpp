#include "arcsym/hal/socketcan/socketcan_transport.hpp"

#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "arcsym/hal/canopen/cob_id.hpp"

namespace arcsym::hal::socketcan {

const char* to_string(OpenStatus s) {
  switch (s) {
    case OpenStatus::Ok:
      return "ok";
    case OpenStatus::NoSuchInterface:
      return "no such CAN interface";
    case OpenStatus::SocketFailed:
      return "socket(PF_CAN, SOCK_RAW, CAN_RAW) failed";
    case OpenStatus::BindFailed:
      return "bind to the CAN interface failed";
    case OpenStatus::OptionFailed:
      return "setsockopt on the CAN socket failed";
  }
  return "?";
}

SocketCanTransport::~SocketCanTransport() {
  close();
}

void SocketCanTransport::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

OpenStatus SocketCanTransport::open(const char* iface, std::span<const can_filter> filters,
                                    can_err_mask_t err_mask) {
  close();
  const unsigned ifindex = if_nametoindex(iface);
  if (ifindex == 0) {
    errno_ = errno;
    return OpenStatus::NoSuchInterface;
  }
  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) {
    errno_ = errno;
    return OpenStatus::SocketFailed;
  }
  auto opt_fail = [this] {
    errno_ = errno;
    close();
    return OpenStatus::OptionFailed;
  };
  // Filters before bind, so no unfiltered frame is ever queued.
  if (!filters.empty()) {
    if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
                   static_cast<socklen_t>(filters.size_bytes())) != 0)
      return opt_fail();
  }
  if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) != 0)
    return opt_fail();
  const int one = 1;
  have_ovfl_ = setsockopt(fd_, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one) == 0;
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(ifindex);
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    errno_ = errno;
    close();
    return OpenStatus::BindFailed;
  }
  return OpenStatus::Ok;
}

TxResult SocketCanTransport::send(const canopen::Frame& f) {
  if (fd_ < 0) return TxResult::Error;
  const ssize_t n = ::write(fd_, &f, sizeof f);
  if (n == static_cast<ssize_t>(sizeof f)) {
    ++counters_.sent;
    return TxResult::Sent;
  }
  errno_ = n < 0 ? errno : EIO;
  // ENOBUFS: the interface's tx queue is full; EAGAIN: the socket send buffer is. Either way
  // the cycle must not wait: the frame is lost and counted.
  if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS || errno == EINTR)) {
    ++counters_.unsent;
    return TxResult::WouldBlock;
  }
  return TxResult::Error;
}

RxResult SocketCanTransport::receive(canopen::Frame& f) {
  if (fd_ < 0) return RxResult::Error;
  iovec iov{&f, sizeof f};
  alignas(cmsghdr) unsigned char control[CMSG_SPACE(sizeof(std::uint32_t))];
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof control;
  const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return RxResult::Empty;
    errno_ = errno;
    return RxResult::Error;
  }
  if (have_ovfl_) {
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
        std::uint32_t v = 0;
        std::memcpy(&v, CMSG_DATA(c), sizeof v);
        counters_.rx_dropped += static_cast<std::uint32_t>(v - last_ovfl_);  // wraps correctly
        last_ovfl_ = v;
      }
    }
  }
  // A CAN FD frame (CANFD_MTU) cannot arrive: CAN_RAW_FD_FRAMES is off. Anything short is odd.
  if (n != static_cast<ssize_t>(sizeof f)) return RxResult::Empty;
  ++counters_.received;
  if (f.can_id & CAN_ERR_FLAG) ++counters_.error_frames;
  return RxResult::Frame;
}

std::size_t master_filters(std::span<const std::uint8_t> nodes, can_filter* out, std::size_t cap) {
  std::size_t k = 0;
  // Exact match on the 11-bit id; EFF and RTR bits in the mask exclude extended/remote frames.
  const canid_t mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
  for (std::uint8_t node : nodes) {
    const std::uint32_t ids[] = {canopen::tpdo1_cob_id(node), canopen::emcy_cob_id(node),
                                 canopen::sdo_tx_cob_id(node), canopen::heartbeat_cob_id(node)};
    for (std::uint32_t id : ids) {
      if (k == cap) return k;
      out[k++] = can_filter{id, mask};
    }
  }
  return k;
}

}  // namespace arcsym::hal::socketcan
