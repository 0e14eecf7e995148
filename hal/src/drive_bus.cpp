#include "arcsym/hal/drive_bus.hpp"

namespace arcsym::hal {

const char* to_string(BusStatus s) {
  switch (s) {
    case BusStatus::Ok:
      return "ok";
    case BusStatus::Fault:
      return "fault";
    case BusStatus::Timeout:
      return "timeout";
    case BusStatus::ConfigError:
      return "configuration error";
    case BusStatus::TransportError:
      return "transport error";
    case BusStatus::NotReady:
      return "not ready";
    case BusStatus::BusLoadTooHigh:
      return "bus load too high";
  }
  return "?";
}

const char* to_string(FaultKind k) {
  switch (k) {
    case FaultKind::Emcy:
      return "emcy";
    case FaultKind::HeartbeatLost:
      return "heartbeat-lost";
    case FaultKind::DriveFault:
      return "drive-fault";
    case FaultKind::SdoAbort:
      return "sdo-abort";
    case FaultKind::SdoTimeout:
      return "sdo-timeout";
    case FaultKind::BusError:
      return "bus-error";
    case FaultKind::NmtState:
      return "nmt-state";
  }
  return "?";
}

}  // namespace arcsym::hal
