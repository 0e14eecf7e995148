/// \file
/// CanopenMaster: the DriveBus over any FrameTransport (a SocketCAN raw socket on the target,
/// the in-process bus in host tests). A thin composition of one module per CiA 301 service,
/// in the shape of CANopenNode, each with its own header and its storage held here:
///   sdo_client.hpp  SDO client per drive (expedited, segmented upload, timeouts, retries)
///   nmt.hpp         NMT commands, heartbeat consumer per drive, the master's own producer
///   emcy.hpp        EMCY consumer per drive
///   pdo.hpp         RPDO1 / TPDO1 packed and unpacked by each drive's configured mapping
///   bring_up.hpp    the SDO script that configures a drive from its DriveSetup
///
/// Bring-up (blocking, bounded by bring_up_timeout_ns; or stepwise with begin/step):
///   1. NMT Reset Node to each drive; wait briefly for its boot-up message; the master's own
///      heartbeat starts,
///   2. per drive, in parallel, one SDO at a time: the script of bring_up.hpp (device type,
///      identity, device name, PDO mappings, heartbeats, SYNC, CSP mode, interpolation period,
///      position limits, quick-stop option, following-error window),
///   3. NMT Start; from here RPDO1 per drive then SYNC every cycle, drives answer TPDO1,
///   4. controlword 0x06 -> 0x07 -> 0x0F (fault reset first if a drive is in Fault), always
///      commanding the drive's own actual position so that enabling cannot move the arm. A
///      drive that reports a position outside its software limits (DriveSetup) is not enabled:
///      bring-up fails (Fault) and says so.
/// Cycle: drain at most max_rx_per_call frames, check heartbeat deadlines, send one RPDO1 per
/// drive and one SYNC, and the master's heartbeat when it is due. On a fault (EMCY, drive
/// Fault, heartbeat loss) every drive is quick-stopped in the same cycle when
/// quick_stop_on_fault is set. Targets the master picks itself (quick stop, disable) hold the
/// drive's reported position clamped to its software limits, so no TPDO, however corrupt, makes
/// the master command a drive beyond them.
/// The welding power source, when configured, is one more node of the same bring-up (its own
/// short script, build_power_source_script) and of every cycle (its RPDO1 before the SYNC, its
/// TPDO1 after); its EMCY, heartbeat loss or fault bit are reported in CycleFeedback::arc and
/// quick-stop no drive: the controller decides what a lost arc means.
/// Real time: nothing here allocates or throws, and every call is bounded.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "arcsym/hal/bus_load.hpp"
#include "arcsym/hal/canopen/bring_up.hpp"
#include "arcsym/hal/canopen/codec.hpp"
#include "arcsym/hal/canopen/emcy.hpp"
#include "arcsym/hal/canopen/master_config.hpp"
#include "arcsym/hal/canopen/nmt.hpp"
#include "arcsym/hal/canopen/pdo.hpp"
#include "arcsym/hal/canopen/power_source.hpp"
#include "arcsym/hal/canopen/sdo_client.hpp"
#include "arcsym/hal/clock.hpp"
#include "arcsym/hal/drive_bus.hpp"
#include "arcsym/hal/fault_queue.hpp"
#include "arcsym/hal/transport.hpp"

namespace arcsym::hal::canopen {

/// The CANopen master as a DriveBus over any FrameTransport. Holds all its state in fixed storage:
/// it never allocates and never throws; every call is bounded by fixed loop counts and the
/// configured timeouts. Not thread-safe: one thread (the cycle) calls it.
class CanopenMaster final : public DriveBus {
 public:
  /// A master on `transport` with time from `clock` (both must outlive it) and configuration `cfg`
  /// (copied; check it with validate()).
  CanopenMaster(FrameTransport& transport, Clock& clock, const MasterConfig& cfg);

  /// Brings every configured drive up to Operation Enabled (blocking, bounded by
  /// bring_up_timeout_ns): Ok, Timeout, ConfigError, TransportError or BusLoadTooHigh.
  BusStatus bring_up() override;
  BusStatus cycle(const JointVector& targets_rad, CycleFeedback& out) override;
  BusStatus quick_stop() override;
  BusStatus disable() override;
  void set_arc(const ArcCommand& c) override { arc_command_ = power_source_outputs(c); }
  bool next_fault(FaultEvent& out) override;
  /// Frame and fault counters since construction.
  BusCounters counters() const override;

  /// Validates the configuration and the bus load; Ok or ConfigError / BusLoadTooHigh.
  BusStatus validate() const;
  /// Stepwise bring-up: begin, then step until it returns anything but NotReady.
  BusStatus begin_bring_up();
  /// One step of a stepwise bring-up (never blocks); NotReady while it is still going.
  BusStatus step_bring_up();

  /// The bus load this configuration puts on the bus (computed at construction).
  const BusLoad& bus_load() const { return load_; }
  /// The bus the load is computed for (bit rate, cycle, kind).
  BusLoadConfig bus_load_config() const;
  /// The feedback of the last cycle.
  const CycleFeedback& feedback() const { return feedback_; }
  /// Why bring-up or validation failed, for the operator ("node 3: SDO download 0x6060:00 =
  /// 0x03 aborted: 0x06090030 invalid value for parameter ...").
  const char* failure() const { return failure_; }
  /// What bring-up read from the drive of an axis (0x1000, 0x1018, 0x1008); the name is ""
  /// before its upload finished and for axes not on this bus.
  const DriveIdentity& identity(std::size_t axis) const;
  /// What bring-up read from the power source ("" name without one).
  const DriveIdentity& power_source_identity() const { return source_.setup.identity(); }
  /// The device name 0x1008 the drive of `axis` reported ("" before bring-up read it).
  const char* device_name(std::size_t axis) const { return identity(axis).name; }

 private:
  enum class Mode : std::uint8_t { Idle, BringUp, Running, QuickStop, Disabled };
  enum class Phase : std::uint8_t { Boot, Configure, Enable, Done };

  struct Axis {
    std::uint8_t id = 0;
    bool present = false;
    HeartbeatConsumer heartbeat;
    EmcyConsumer emcy;
    SdoClient sdo;
    DriveBringUp setup;
    Cia402Pdos pdos;
    bool configured = false;  // the bring-up script completed
    // process data
    bool tpdo_seen = false;
    bool fresh = false;
    std::uint16_t statusword = 0;
    std::int32_t actual = 0;
    Cia402State state = Cia402State::Unknown;
    std::uint16_t cw = 0;
    std::int32_t target = 0;
    bool fault = false;
  };

  void drain(std::int64_t now);
  void handle(const Frame& f, std::int64_t now);
  // Per service, for slot 0..kAxes-1 (a drive) or kAxes (the power source).
  void handle_tpdo(Axis& a, const Frame& f);
  void handle_source_tpdo(Axis& a, const Frame& f);
  void handle_emcy(Axis& a, std::size_t slot, const Frame& f, std::int64_t now);
  void handle_heartbeat(Axis& a, std::size_t slot, const Frame& f, std::int64_t now);
  void handle_sdo(Axis& a, std::size_t slot, const Frame& f, std::int64_t now);
  // Runs an axis's bring-up script as far as it can go now; false after a failure.
  bool configure(Axis& a, std::size_t axis, std::int64_t now);
  // The phases of step_bring_up: nullopt goes on to the next phase in the same step.
  BusStatus fail_bring_up_timeout();
  std::optional<BusStatus> step_boot(std::int64_t now);
  std::optional<BusStatus> step_configure(std::int64_t now);
  std::optional<BusStatus> step_enable(std::int64_t now);
  void enter_running();
  void check_heartbeats(std::int64_t now);
  void check_drive_faults(std::int64_t now);
  void send_process_data(const JointVector* targets, std::int64_t now);
  void send_heartbeat(std::int64_t now);
  void send(const Frame& f);
  void push_fault(const FaultEvent& e);
  void fill_feedback();
  BusStatus fail(BusStatus s);
  bool any_fault() const;

  FrameTransport& tx_;
  Clock& clock_;
  MasterConfig cfg_;
  BusLoad load_{};
  std::array<Axis, kAxes> axes_{};
  std::array<std::int8_t, kMaxNodeId + 1> axis_of_node_{};
  // The power source: brought up like a drive (its own SDO client, heartbeat and EMCY
  // consumers), its faults kept here rather than queued as a drive's.
  static constexpr std::int8_t kSourceSlot = static_cast<std::int8_t>(kAxes);
  Axis source_{};
  PowerSourceOutputs arc_command_{};
  PowerSourceInputs arc_inputs_{};
  std::uint16_t arc_emcy_ = 0;
  HeartbeatProducer heartbeat_;
  Mode mode_ = Mode::Idle;
  Phase phase_ = Phase::Boot;
  BusStatus config_failure_ = BusStatus::Ok;  // set by the bring-up script while draining
  std::int64_t phase_start_ns_ = 0;
  std::int64_t deadline_ns_ = 0;
  std::int64_t next_sync_ns_ = 0;
  bool transport_failed_ = false;
  BusCounters counters_{};
  TransportCounters tx_base_{};
  CycleFeedback feedback_{};

  FaultQueue faults_;

  mutable char failure_[320] = {};  // written by validate() too
};

}  // namespace arcsym::hal::canopen
