/// \file
/// DriveBus: the one interface the firmware cycle uses to command the six joint drives.
///
/// Life cycle:  bring_up() once, before the real-time loop (it may block, bounded by the
///              configured timeout: it configures every drive by SDO and walks the CiA 402
///              state machine to Operation Enabled in Cyclic Synchronous Position mode);
///              cycle() once per control period; quick_stop() / disable() at any time.
/// Rules:       no heap, no exceptions, every call bounded (fixed loop counts); errors are
///              returned as BusStatus values, faults are queued as FaultEvent records.
/// Real time: nothing here allocates or throws, and every call is bounded.
#pragma once

#include <array>
#include <cstdint>

#include "arcsym/hal/arc_io.hpp"
#include "arcsym/hal/canopen/cia402.hpp"
#include "arcsym/hal/joint_encoder.hpp"

namespace arcsym::hal {

/// One value per axis, joint 1 first (radians for positions).
using JointVector = std::array<double, kAxes>;

/// What a DriveBus call reports.
enum class BusStatus : std::uint8_t {
  Ok,
  Fault,           // at least one axis is faulted or lost; see next_fault()
  Timeout,         // bring-up did not finish in time
  ConfigError,     // invalid configuration, wrong device, an SDO abort during bring-up
  TransportError,  // the interface is gone
  NotReady,        // cycle() before a successful bring_up()
  BusLoadTooHigh,  // the configuration would exceed the bus-load limit
};

/// The status's name ("Fault"), a static string.
const char* to_string(BusStatus s);

/// One axis's state after a cycle.
struct AxisFeedback {
  /// actual joint position [rad], from position_counts through the encoder scaling
  double position_rad = 0.0;
  std::int32_t position_counts = 0;  ///< actual position the drive reported [counts]
  std::int32_t target_counts = 0;    ///< what this cycle commanded
  std::uint16_t statusword = 0;      ///< the drive's last statusword 0x6041
  /// its CiA 402 state decoded from the statusword
  canopen::Cia402State state = canopen::Cia402State::Unknown;
  bool fault = false;  ///< drive in Fault/Fault Reaction, EMCY received, or node lost
  bool lost = false;   ///< heartbeat consumer time expired
  bool fresh = false;  ///< a TPDO arrived since the previous cycle
};

/// What cycle() reports: every axis's feedback and whether any is faulted.
struct CycleFeedback {
  std::array<AxisFeedback, kAxes> axes{};  ///< per axis, joint 1 first
  std::uint64_t cycle = 0;                 ///< cycles since bring-up
  bool any_fault = false;                  ///< an axis is faulted or lost (the power source not)
  ArcFeedback arc{};                       ///< the welding power source (present: false if none)
};

/// What kind of fault a FaultEvent records.
enum class FaultKind : std::uint8_t {
  Emcy,           // the drive sent an emergency message (code, register below)
  HeartbeatLost,  // no heartbeat within the consumer time
  DriveFault,     // statusword says Fault without an EMCY seen, or the drive left Operation Enabled
                  // on its own while the master commanded it (statusword in detail)
  SdoAbort,       // bring-up: the drive refused an object (abort code in detail)
  SdoTimeout,     // bring-up: the drive did not answer an SDO
  BusError,       // an error frame (bus-off, controller problems; CAN error class in detail)
  NmtState,  // the drive's heartbeat says it left Operational (reset, stopped); state in detail
};

/// The kind's name ("heartbeat lost"), a static string.
const char* to_string(FaultKind k);

/// A fault the bus saw, queued for the supervisor (next_fault()).
struct FaultEvent {
  FaultKind kind = FaultKind::Emcy;  ///< what happened
  std::uint8_t axis = 0;             ///< 0-based axis; 0xFF when the bus as a whole is concerned
  std::uint8_t node = 0;             ///< CANopen node id; 0 for the bus
  std::uint16_t emcy_code = 0;       ///< the EMCY error code (Emcy)
  std::uint8_t error_register = 0;   ///< the error register 0x1001 (Emcy)
  std::uint32_t detail = 0;          ///< SDO abort code / object, or error-frame class bits
  std::int64_t time_ns = 0;          ///< when the master noticed
};

/// What a bus has done since it was made: cycles, frames and faults.
struct BusCounters {
  std::uint64_t cycles = 0;               ///< cycles run
  std::uint64_t frames_sent = 0;          ///< frames sent
  std::uint64_t frames_unsent = 0;        ///< send queue full: counted, never waited for
  std::uint64_t frames_received = 0;      ///< frames received
  std::uint64_t rx_dropped = 0;           ///< receive queue overflow reported by the transport
  std::uint64_t rx_ignored = 0;           ///< malformed or unexpected frames
  std::uint64_t rx_drain_limit_hits = 0;  ///< cycles that left frames queued (drain bound)
  std::uint64_t tpdo_missing = 0;         ///< axis-cycles without a fresh TPDO
  std::uint64_t heartbeat_losses = 0;     ///< heartbeat losses declared
  std::uint64_t emcy_received = 0;        ///< EMCY messages received
  std::uint64_t error_frames = 0;         ///< CAN error frames received
  std::uint64_t faults_dropped = 0;       ///< fault queue overflow
};

/// The bus-neutral interface to the six joint drives that the firmware cycle uses (CANopen over
/// SocketCAN, or simulated drives). No call allocates, throws or blocks beyond its documented
/// bound; errors are BusStatus values. Objects are owned by value: not deletable through the
/// interface.
class DriveBus {
 public:
  /// Brings the drives up to Operation Enabled in Cyclic Synchronous Position mode. Before the
  /// cycle; may block, bounded by the configured timeout.
  virtual BusStatus bring_up() = 0;
  /// Publish six joint targets (rad) and collect the latest actual positions and status.
  /// Targets are ignored while quick-stopping or disabled (the drives hold / ramp down).
  virtual BusStatus cycle(const JointVector& targets_rad, CycleFeedback& out) = 0;
  /// Controlword quick stop (0x02) to every drive; the drives ramp down and hold.
  virtual BusStatus quick_stop() = 0;
  /// Shutdown (0x06) to every drive: power stage off, drives back to Ready to Switch On.
  virtual BusStatus disable() = 0;
  /// What the welding power source is to do, sent with every cycle from the next one on (all
  /// off until the first call, and while disabled). Ignored by a bus without a power source.
  virtual void set_arc(const ArcCommand& c) = 0;
  /// Pop the oldest queued fault; false when none is pending.
  virtual bool next_fault(FaultEvent& out) = 0;
  /// Frame and fault counters since the bus was made.
  virtual BusCounters counters() const = 0;

 protected:
  ~DriveBus() = default;
};

}  // namespace arcsym::hal
