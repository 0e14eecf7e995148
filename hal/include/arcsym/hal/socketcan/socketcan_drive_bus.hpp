// The real drive bus: a CanopenMaster on a filtered SocketCAN raw socket with the monotonic
// clock. One object, no heap: open() once at start-up, then use master() as the DriveBus.
#pragma once

#include <optional>

#include "arcsym/hal/canopen/master.hpp"
#include "arcsym/hal/clock.hpp"
#include "arcsym/hal/socketcan/socketcan_transport.hpp"

namespace arcsym::hal::socketcan {

class SocketCanDriveBus {
 public:
  OpenStatus open(const char* iface, const canopen::MasterConfig& cfg);
  canopen::CanopenMaster& master() { return *master_; }
  SocketCanTransport& transport() { return transport_; }

 private:
  SocketCanTransport transport_;
  MonotonicClock clock_;
  std::optional<canopen::CanopenMaster> master_;
};

}  // namespace arcsym::hal::socketcan
