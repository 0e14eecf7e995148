// The narrow seam under the CANopen master: send or receive one classical CAN frame, never
// blocking. The SocketCAN raw socket is the real backend; the in-process bus (bus/) lets the
// master and emulated drives run against each other in a host unit test.
#pragma once

#include <cstdint>

#include "arcsym/hal/canopen/frame.hpp"

namespace arcsym::hal {

enum class TxResult : std::uint8_t {
  Sent,
  WouldBlock,  // queue full (EAGAIN/ENOBUFS): the frame was not sent and is counted
  Error,       // the interface is gone or misconfigured
};

enum class RxResult : std::uint8_t {
  Frame,  // one frame (data or error frame, CAN_ERR_FLAG) was written to the argument
  Empty,  // nothing pending
  Error,
};

struct TransportCounters {
  std::uint64_t sent = 0;
  std::uint64_t unsent = 0;  // WouldBlock on send
  std::uint64_t received = 0;
  std::uint64_t rx_dropped = 0;  // frames the receive queue lost (kernel SO_RXQ_OVFL, or full)
  std::uint64_t error_frames = 0;
};

class FrameTransport {
 public:
  virtual TxResult send(const canopen::Frame& f) = 0;
  virtual RxResult receive(canopen::Frame& f) = 0;
  virtual TransportCounters counters() const = 0;

 protected:
  // Not deletable through the interface: objects are owned by value, never by the heap.
  ~FrameTransport() = default;
};

}  // namespace arcsym::hal
