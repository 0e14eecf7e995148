/// \file
/// The narrow seam under the CANopen master: send or receive one classical CAN frame, never
/// blocking. The SocketCAN raw socket is the real backend; the in-process bus (bus/) lets the
/// master and emulated drives run against each other in a host unit test.
/// Real time: nothing here allocates or throws, and every call is bounded.
#pragma once

#include <cstdint>

#include "arcsym/hal/canopen/frame.hpp"

namespace arcsym::hal {

/// What a send did.
enum class TxResult : std::uint8_t {
  Sent,
  WouldBlock,  // queue full (EAGAIN/ENOBUFS): the frame was not sent and is counted
  Error,       // the interface is gone or misconfigured
};

/// What a receive found.
enum class RxResult : std::uint8_t {
  Frame,  // one frame (data or error frame, CAN_ERR_FLAG) was written to the argument
  Empty,  // nothing pending
  Error,
};

/// What a transport has carried since it was opened.
struct TransportCounters {
  std::uint64_t sent = 0;          ///< frames sent
  std::uint64_t unsent = 0;        ///< WouldBlock on send
  std::uint64_t received = 0;      ///< frames received
  std::uint64_t rx_dropped = 0;    ///< frames the receive queue lost (kernel SO_RXQ_OVFL, or full)
  std::uint64_t error_frames = 0;  ///< CAN error frames received
};

/// A CAN frame transport (a SocketCAN socket, or an endpoint of the in-process bus): non-blocking
/// send and receive of one frame. Implementations never allocate, throw or block.
class FrameTransport {
 public:
  /// Sends one frame without blocking.
  virtual TxResult send(const canopen::Frame& f) = 0;
  /// Receives one pending frame without blocking.
  virtual RxResult receive(canopen::Frame& f) = 0;
  /// What the transport has carried so far.
  virtual TransportCounters counters() const = 0;

 protected:
  // Not deletable through the interface: objects are owned by value, never by the heap.
  ~FrameTransport() = default;
};

}  // namespace arcsym::hal
