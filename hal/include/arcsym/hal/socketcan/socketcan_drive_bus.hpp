/// \file
/// The real drive bus: a CanopenMaster on a filtered SocketCAN raw socket with the monotonic
/// clock. One object, no heap: open() once at start-up, then use master() as the DriveBus.
/// open() is set-up, before the cycle; nothing here allocates or throws.
#pragma once

#include <optional>

#include "arcsym/hal/canopen/master.hpp"
#include "arcsym/hal/clock.hpp"
#include "arcsym/hal/socketcan/socketcan_transport.hpp"

namespace arcsym::hal::socketcan {

/// The CANopen master on a Linux SocketCAN interface: the socket, the real clock and the master in
/// one object, set up by open() before the cycle. Owns no heap memory (the master is held in
/// place).
class SocketCanDriveBus {
 public:
  /// Opens `iface` (a raw CAN socket with the master's filters and error classes) and makes the
  /// master on it with `cfg`; Ok or why not. Before the cycle.
  OpenStatus open(const char* iface, const canopen::MasterConfig& cfg);
  /// The master (only after open() returned Ok).
  canopen::CanopenMaster& master() { return *master_; }
  /// The socket under the master.
  SocketCanTransport& transport() { return transport_; }

 private:
  SocketCanTransport transport_;
  MonotonicClock clock_;
  std::optional<canopen::CanopenMaster> master_;
};

}  // namespace arcsym::hal::socketcan
