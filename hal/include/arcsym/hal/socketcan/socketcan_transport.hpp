// SocketCanTransport: FrameTransport over a Linux raw CAN socket (PF_CAN, SOCK_RAW, CAN_RAW).
//   - non-blocking (O_NONBLOCK): send never waits; EAGAIN/ENOBUFS count the frame as unsent,
//   - CAN_RAW_FILTER: the kernel delivers only the identifiers the caller lists, so traffic of
//     other devices (or a flood on low-priority ids) never reaches this socket's queue,
//   - CAN_RAW_ERR_FILTER: error frames of the selected classes arrive as CAN_ERR_FLAG frames,
//   - SO_RXQ_OVFL: the kernel's count of frames dropped on a full receive queue is read from
//     each recvmsg's control data.
// open() is the only call that may fail for configuration reasons; it does not allocate.
#pragma once

#include <linux/can.h>
#include <linux/can/error.h>

#include <cstddef>
#include <cstdint>
#include <span>

#include "arcsym/hal/transport.hpp"

namespace arcsym::hal::socketcan {

enum class OpenStatus : std::uint8_t {
  Ok,
  NoSuchInterface,
  SocketFailed,
  BindFailed,
  OptionFailed
};
const char* to_string(OpenStatus s);

class SocketCanTransport final : public FrameTransport {
 public:
  SocketCanTransport() = default;
  SocketCanTransport(const SocketCanTransport&) = delete;
  SocketCanTransport& operator=(const SocketCanTransport&) = delete;
  ~SocketCanTransport();

  // filters empty = receive everything. err_mask = CAN_ERR_* classes to receive (0 = none).
  OpenStatus open(const char* iface, std::span<const can_filter> filters, can_err_mask_t err_mask);
  void close();
  bool is_open() const { return fd_ >= 0; }
  int fd() const { return fd_; }  // for poll() in tools; the cycle never blocks on it
  int last_errno() const { return errno_; }

  TxResult send(const canopen::Frame& f) override;
  RxResult receive(canopen::Frame& f) override;
  TransportCounters counters() const override { return counters_; }

 private:
  int fd_ = -1;
  int errno_ = 0;
  bool have_ovfl_ = false;
  std::uint32_t last_ovfl_ = 0;
  TransportCounters counters_{};
};

// The error classes a master wants to see: everything that says the bus is unhealthy.
inline constexpr can_err_mask_t kMasterErrorMask =
    CAN_ERR_TX_TIMEOUT | CAN_ERR_LOSTARB | CAN_ERR_CRTL | CAN_ERR_PROT | CAN_ERR_TRX | CAN_ERR_ACK |
    CAN_ERR_BUSOFF | CAN_ERR_BUSERROR | CAN_ERR_RESTARTED;

// Exact-match filters for what a CANopen master hears from nodes: TPDO1, EMCY, SDO response
// and heartbeat of each node. Writes 4 * nodes.size() filters (at most cap) and returns the count.
std::size_t master_filters(std::span<const std::uint8_t> nodes, can_filter* out, std::size_t cap);

}  // namespace arcsym::hal::socketcan
