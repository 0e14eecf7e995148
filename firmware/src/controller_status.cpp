#include "arcsym/firmware/controller_status.hpp"

namespace arcsym::firmware {

const char* to_string(ControllerState s) {
  switch (s) {
    case ControllerState::boot:
      return "boot";
    case ControllerState::configured:
      return "configured";
    case ControllerState::idle:
      return "idle";
    case ControllerState::running:
      return "running";
    case ControllerState::stopping:
      return "stopping";
    case ControllerState::fault:
      return "fault";
  }
  return "?";
}

const char* to_string(StopReason r) {
  switch (r) {
    case StopReason::none:
      return "none";
    case StopReason::path_complete:
      return "path complete";
    case StopReason::operator_stop:
      return "operator stop";
    case StopReason::joint_limit:
      return "joint limit";
    case StopReason::velocity_limit:
      return "velocity limit";
    case StopReason::acceleration_limit:
      return "acceleration limit";
    case StopReason::following_error:
      return "following error";
    case StopReason::drive_fault:
      return "drive fault";
    case StopReason::heartbeat_lost:
      return "heartbeat lost";
    case StopReason::singularity:
      return "singularity";
    case StopReason::path_underrun:
      return "path underrun";
    case StopReason::bad_sample:
      return "bad sample";
    case StopReason::host_lost:
      return "host lost";
    case StopReason::shutdown:
      return "shutdown";
    case StopReason::bus_error:
      return "bus error";
    case StopReason::arc_not_established:
      return "arc not established";
    case StopReason::arc_lost:
      return "arc lost";
    case StopReason::arc_fault:
      return "power source fault";
  }
  return "?";
}

bool needs_quick_stop(StopReason r) {
  // The drives cannot be trusted to follow a ramp when one of them is gone or faulted, or the
  // bus itself failed: let every drive stop on its own quick-stop ramp.
  return r == StopReason::drive_fault || r == StopReason::heartbeat_lost ||
         r == StopReason::following_error || r == StopReason::bus_error;
}

}  // namespace arcsym::firmware
