#include "arcsym/hal/canopen/cia402.hpp"

namespace arcsym::hal::canopen {

const char* to_string(Cia402State s) {
  switch (s) {
    case Cia402State::NotReadyToSwitchOn:
      return "not-ready-to-switch-on";
    case Cia402State::SwitchOnDisabled:
      return "switch-on-disabled";
    case Cia402State::ReadyToSwitchOn:
      return "ready-to-switch-on";
    case Cia402State::SwitchedOn:
      return "switched-on";
    case Cia402State::OperationEnabled:
      return "operation-enabled";
    case Cia402State::QuickStopActive:
      return "quick-stop-active";
    case Cia402State::FaultReactionActive:
      return "fault-reaction-active";
    case Cia402State::Fault:
      return "fault";
    case Cia402State::Unknown:
      break;
  }
  return "unknown";
}

Cia402State decode_statusword(std::uint16_t sw) {
  const std::uint16_t m4f = sw & 0x4F;
  const std::uint16_t m6f = sw & 0x6F;
  if (m4f == 0x00) return Cia402State::NotReadyToSwitchOn;
  if (m4f == 0x40) return Cia402State::SwitchOnDisabled;
  if (m6f == 0x21) return Cia402State::ReadyToSwitchOn;
  if (m6f == 0x23) return Cia402State::SwitchedOn;
  if (m6f == 0x27) return Cia402State::OperationEnabled;
  if (m6f == 0x07) return Cia402State::QuickStopActive;
  if (m4f == 0x0F) return Cia402State::FaultReactionActive;
  if (m4f == 0x08) return Cia402State::Fault;
  return Cia402State::Unknown;
}

std::uint16_t statusword_state_bits(Cia402State s) {
  switch (s) {
    case Cia402State::NotReadyToSwitchOn:
      return 0x0000;
    case Cia402State::SwitchOnDisabled:
      return 0x0040;
    case Cia402State::ReadyToSwitchOn:
      return 0x0021;
    case Cia402State::SwitchedOn:
      return 0x0023;
    case Cia402State::OperationEnabled:
      return 0x0027;
    case Cia402State::QuickStopActive:
      return 0x0007;
    case Cia402State::FaultReactionActive:
      return 0x000F;
    case Cia402State::Fault:
      return 0x0008;
    case Cia402State::Unknown:
      break;
  }
  return 0x0008;
}

Cia402Command decode_controlword(std::uint16_t cw, std::uint16_t previous_cw) {
  const bool reset_now = (cw & controlword::kFaultResetBit) != 0;
  const bool reset_before = (previous_cw & controlword::kFaultResetBit) != 0;
  if (reset_now && !reset_before) return Cia402Command::FaultReset;
  if (reset_now) return Cia402Command::None;
  // Bit 1 (enable voltage) low wins over everything, then bit 2 (quick stop, active low).
  if ((cw & 0x0002) == 0) return Cia402Command::DisableVoltage;
  if ((cw & 0x0004) == 0) return Cia402Command::QuickStop;
  if ((cw & 0x0001) == 0) return Cia402Command::Shutdown;  // 0bxxxxx110
  if ((cw & 0x0008) == 0) return Cia402Command::SwitchOn;  // 0bxxxx0111
  return Cia402Command::EnableOperation;                   // 0bxxxx1111
}

Cia402State next_state(Cia402State s, Cia402Command c) {
  using S = Cia402State;
  using C = Cia402Command;
  switch (s) {
    case S::SwitchOnDisabled:
      if (c == C::Shutdown) return S::ReadyToSwitchOn;  // 2
      break;
    case S::ReadyToSwitchOn:
      if (c == C::SwitchOn) return S::SwitchedOn;                                   // 3
      if (c == C::EnableOperation) return S::OperationEnabled;                      // 3 + 4
      if (c == C::DisableVoltage || c == C::QuickStop) return S::SwitchOnDisabled;  // 7
      break;
    case S::SwitchedOn:
      if (c == C::EnableOperation) return S::OperationEnabled;                      // 4
      if (c == C::Shutdown) return S::ReadyToSwitchOn;                              // 6
      if (c == C::DisableVoltage || c == C::QuickStop) return S::SwitchOnDisabled;  // 10
      break;
    case S::OperationEnabled:
      if (c == C::SwitchOn) return S::SwitchedOn;              // 5
      if (c == C::Shutdown) return S::ReadyToSwitchOn;         // 8
      if (c == C::DisableVoltage) return S::SwitchOnDisabled;  // 9
      if (c == C::QuickStop) return S::QuickStopActive;        // 11
      break;
    case S::QuickStopActive:
      if (c == C::DisableVoltage) return S::SwitchOnDisabled;   // 12
      if (c == C::EnableOperation) return S::OperationEnabled;  // 16
      break;
    case S::Fault:
      if (c == C::FaultReset) return S::SwitchOnDisabled;  // 15
      break;
    case S::NotReadyToSwitchOn:
    case S::FaultReactionActive:
    case S::Unknown:
      break;
  }
  return s;
}

std::uint16_t controlword_toward_enabled(Cia402State s, std::uint16_t previous_cw) {
  switch (s) {
    case Cia402State::Fault:
      return (previous_cw & controlword::kFaultResetBit) ? controlword::kDisableVoltage
                                                         : controlword::kFaultResetBit;
    case Cia402State::SwitchOnDisabled:
      return controlword::kShutdown;
    case Cia402State::ReadyToSwitchOn:
      return controlword::kSwitchOn;
    case Cia402State::SwitchedOn:
    case Cia402State::OperationEnabled:
      return controlword::kEnableOperation;
    // From Quick Stop Active go the long way round (12, then 2, 3, 4) rather than jumping
    // straight back with 16: the master re-reads the position before enabling again.
    case Cia402State::QuickStopActive:
    case Cia402State::NotReadyToSwitchOn:
    case Cia402State::FaultReactionActive:
    case Cia402State::Unknown:
      break;
  }
  return controlword::kDisableVoltage;
}

}  // namespace arcsym::hal::canopen
