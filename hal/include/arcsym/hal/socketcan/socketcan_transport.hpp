/// \file
/// SocketCanTransport: FrameTransport over a Linux raw CAN socket (PF_CAN, SOCK_RAW, CAN_RAW).
///   - non-blocking (O_NONBLOCK): send never waits; EAGAIN/ENOBUFS count the frame as unsent,
///   - CAN_RAW_FILTER: the kernel delivers only the identifiers the caller lists, so traffic of
///     other devices (or a flood on low-priority ids) never reaches this socket's queue,
///   - CAN_RAW_ERR_FILTER: error frames of the selected classes arrive as CAN_ERR_FLAG frames,
///   - SO_RXQ_OVFL: the kernel's count of frames dropped on a full receive queue is read from
///     each recvmsg's control data.
/// open() is the only call that may fail for configuration reasons; it does not allocate.
/// Opening is set-up (system calls, before the cycle); send and receive never block, allocate or
/// throw.
#pragma once

#include <linux/can.h>
#include <linux/can/error.h>

#include <cstddef>
#include <cstdint>
#include <span>

#include "arcsym/hal/transport.hpp"

namespace arcsym::hal::socketcan {

/// Why opening a SocketCAN socket failed (last_errno() has the system's reason).
enum class OpenStatus : std::uint8_t {
  Ok,
  NoSuchInterface,
  SocketFailed,
  BindFailed,
  OptionFailed
};
/// The status's name, a static string.
const char* to_string(OpenStatus s);

/// A raw SocketCAN socket (PF_CAN, CAN_RAW) as a FrameTransport: non-blocking sends and receives,
/// kernel receive-overflow counting. Not copyable; closes its socket when destroyed. Never
/// allocates or throws.
class SocketCanTransport final : public FrameTransport {
 public:
  SocketCanTransport() = default;
  SocketCanTransport(const SocketCanTransport&) = delete;
  SocketCanTransport& operator=(const SocketCanTransport&) = delete;
  ~SocketCanTransport();

  /// filters empty = receive everything. err_mask = CAN_ERR_* classes to receive (0 = none).
  OpenStatus open(const char* iface, std::span<const can_filter> filters, can_err_mask_t err_mask);
  /// Closes the socket (nothing when not open).
  void close();
  /// True while the socket is open.
  bool is_open() const { return fd_ >= 0; }
  int fd() const { return fd_; }  ///< for poll() in tools; the cycle never blocks on it
  /// errno of the last failed system call.
  int last_errno() const { return errno_; }

  /// Writes one frame without blocking: Sent, WouldBlock (queue full, counted) or Error.
  TxResult send(const canopen::Frame& f) override;
  /// Reads one pending frame without blocking: Frame, Empty or Error.
  RxResult receive(canopen::Frame& f) override;
  /// Frames sent, unsent, received and dropped so far.
  TransportCounters counters() const override { return counters_; }

 private:
  int fd_ = -1;
  int errno_ = 0;
  bool have_ovfl_ = false;
  std::uint32_t last_ovfl_ = 0;
  TransportCounters counters_{};
};

/// The error classes a master wants to see: everything that says the bus is unhealthy.
inline constexpr can_err_mask_t kMasterErrorMask =
    CAN_ERR_TX_TIMEOUT | CAN_ERR_LOSTARB | CAN_ERR_CRTL | CAN_ERR_PROT | CAN_ERR_TRX | CAN_ERR_ACK |
    CAN_ERR_BUSOFF | CAN_ERR_BUSERROR | CAN_ERR_RESTARTED;

/// Exact-match filters for what a CANopen master hears from nodes: TPDO1, EMCY, SDO response
/// and heartbeat of each node. Writes 4 * nodes.size() filters (at most cap) and returns the count.
std::size_t master_filters(std::span<const std::uint8_t> nodes, can_filter* out, std::size_t cap);

}  // namespace arcsym::hal::socketcan
