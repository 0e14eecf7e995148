/// \file
/// CiA 402 drive profile: the power state machine as seen through the statusword (0x6041) and
/// driven through the controlword (0x6040). Pure functions, shared by the master (decode,
/// next command toward Operation Enabled) and the drive emulator (command decode, transition).
/// Real time: nothing here allocates or throws, and every call is bounded.
#pragma once

#include <cstdint>

namespace arcsym::hal::canopen {

/// The CiA 402 power state machine's states as the statusword reports them.
enum class Cia402State : std::uint8_t {
  NotReadyToSwitchOn,
  SwitchOnDisabled,
  ReadyToSwitchOn,
  SwitchedOn,
  OperationEnabled,
  QuickStopActive,
  FaultReactionActive,
  Fault,
  Unknown,  // a statusword matching no state pattern
};

/// The state's name ("Operation Enabled"), a static string.
const char* to_string(Cia402State s);

// Statusword bits (CiA 402 6.2.1 / Table 30).
namespace statusword {
inline constexpr std::uint16_t kReadyToSwitchOn = 1u << 0;   ///< bit 0: ready to switch on
inline constexpr std::uint16_t kSwitchedOn = 1u << 1;        ///< bit 1: switched on
inline constexpr std::uint16_t kOperationEnabled = 1u << 2;  ///< bit 2: operation enabled
inline constexpr std::uint16_t kFault = 1u << 3;             ///< bit 3: fault
inline constexpr std::uint16_t kVoltageEnabled = 1u << 4;    ///< bit 4: voltage enabled
inline constexpr std::uint16_t kQuickStop = 1u << 5;         ///< active low: 0 = quick stop running
inline constexpr std::uint16_t kSwitchOnDisabled = 1u << 6;  ///< bit 6: switch on disabled
inline constexpr std::uint16_t kWarning = 1u << 7;           ///< bit 7: warning
/// bit 9: remote (the drive accepts the controlword)
inline constexpr std::uint16_t kRemote = 1u << 9;
inline constexpr std::uint16_t kTargetReached = 1u << 10;   ///< bit 10: target reached
inline constexpr std::uint16_t kInternalLimit = 1u << 11;   ///< bit 11: internal limit active
inline constexpr std::uint16_t kFollowsTarget = 1u << 12;   ///< CSP: drive follows the command
inline constexpr std::uint16_t kFollowingError = 1u << 13;  ///< bit 13: following error (CSP)
}  // namespace statusword

/// Decode the state from bits 0,1,2,3,5,6 with the masks of CiA 402 Table 30.
Cia402State decode_statusword(std::uint16_t sw);

/// The state bits of a statusword for a state (the emulator ORs in voltage/remote/etc.).
std::uint16_t statusword_state_bits(Cia402State s);

// Controlword values of the device control commands (CiA 402 Table 28).
namespace controlword {
/// transition to Switch On Disabled (power off)
inline constexpr std::uint16_t kDisableVoltage = 0x0000;
inline constexpr std::uint16_t kQuickStop = 0x0002;  ///< quick stop: ramp down and hold
inline constexpr std::uint16_t kShutdown = 0x0006;   ///< shutdown: to Ready to Switch On
inline constexpr std::uint16_t kSwitchOn = 0x0007;   ///< also "disable operation"
/// enable operation: to Operation Enabled
inline constexpr std::uint16_t kEnableOperation = 0x000F;
inline constexpr std::uint16_t kFaultResetBit = 0x0080;  ///< acts on its rising edge
}  // namespace controlword

/// A device control command decoded from a controlword (CiA 402 Table 28).
enum class Cia402Command : std::uint8_t {
  None,  // bit 7 held high without an edge: no new command
  DisableVoltage,
  QuickStop,
  Shutdown,
  SwitchOn,         // 0bxxxx0111: switch on, or disable operation from Operation Enabled
  EnableOperation,  // 0bxxxx1111: enable operation, or switch on + enable from Ready
  FaultReset,
};

/// Decode a controlword; the fault reset needs the previous controlword to see the edge.
Cia402Command decode_controlword(std::uint16_t cw, std::uint16_t previous_cw);

/// The device's transition for a command (CiA 402 Figure 17, transitions 2..12, 15, 16 with
/// quick stop option code 5..8 semantics so that 16 is allowed). Faults (13, 14) are raised
/// by the device, not by a command; NotReadyToSwitchOn and FaultReactionActive leave by
/// themselves. Returns the unchanged state when the command does not apply.
Cia402State next_state(Cia402State s, Cia402Command c);

/// The master's next controlword to move a drive from state s toward Operation Enabled.
/// From Fault it alternates 0x00 / 0x80 so that every second frame is a rising edge.
std::uint16_t controlword_toward_enabled(Cia402State s, std::uint16_t previous_cw);

}  // namespace arcsym::hal::canopen
