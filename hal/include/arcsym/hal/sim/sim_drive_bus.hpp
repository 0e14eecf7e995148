/// \file
/// SimDriveBus: six in-process drives behind the DriveBus interface, for the firmware's unit
/// tests. No CAN at all: each cycle advances simulated time by one period, each axis follows
/// its target ideally or as a first-order lag (time constant tau), with a velocity limit, and
/// reports positions quantised to encoder counts. Faults are injected by the test: a drive
/// fault with an EMCY code, heartbeat loss (reported after the consumer time, like the real
/// master), TPDOs lost at a rate (seeded, per axis and cycle), feedback delayed by whole cycles,
/// an axis that stops following its target (a following error), an error frame such as
/// bus-off, and a transport that fails outright. On a fault all axes are quick-stopped (they
/// hold) if so configured. Injection allocates nothing: fixed arrays and an xorshift generator.
/// Real time: nothing here allocates or throws, and every call is bounded.
#pragma once

#include <array>
#include <cstdint>

#include "arcsym/hal/drive_bus.hpp"
#include "arcsym/hal/fault_queue.hpp"
#include "arcsym/hal/sim/sim_power_source.hpp"

namespace arcsym::hal::sim {

/// The simulated drives' parameters.
struct SimConfig {
  std::array<JointEncoder, kAxes> joints = puma560_encoders();  ///< encoder scaling of each axis
  /// node id of each axis, as fault events report it
  std::array<std::uint8_t, kAxes> node_ids = {1, 2, 3, 4, 5, 6};
  JointVector initial_rad{};          ///< where the axes start [rad]
  std::int64_t cycle_ns = 4'000'000;  ///< simulated time per cycle() [ns]
  double tau_s = 0.0;                 ///< 0: ideal following
  /// velocity limit of each axis [rad/s]
  JointVector max_velocity_rad_s = {2.0, 2.0, 2.0, 4.0, 4.0, 4.0};
  /// silence after which a heartbeat loss is reported [ms]
  std::uint16_t consumer_heartbeat_ms = 60;
  bool quick_stop_on_fault = true;        ///< quick-stop every axis on a fault
  std::uint32_t bring_up_cycles = 5;      ///< simulated cycles bring_up() takes
  bool power_source = false;              ///< a welding power source on the bus (SimPowerSource)
  PowerSourceModel power_source_model{};  ///< how it behaves
};

/// Six simulated drives behind the DriveBus interface: no CAN, simulated time advancing one period
/// per cycle(), ideal or first-order following with velocity limits, positions quantised to encoder
/// counts, faults injected by the caller. Fixed storage; never allocates or throws.
class SimDriveBus final : public DriveBus {
 public:
  /// Six drives at cfg.initial_rad, switched off until bring_up().
  explicit SimDriveBus(const SimConfig& cfg);

  BusStatus bring_up() override;
  BusStatus cycle(const JointVector& targets_rad, CycleFeedback& out) override;
  BusStatus quick_stop() override;
  BusStatus disable() override;
  bool next_fault(FaultEvent& out) override;
  BusCounters counters() const override { return counters_; }
  void set_arc(const ArcCommand& c) override { arc_command_ = canopen::power_source_outputs(c); }

  /// The simulated power source, for fault injection (inject_no_ignition, lose_arc, ...).
  SimPowerSource& power_source() { return source_; }
  /// What the power source was last told (its outputs as they would be on the bus).
  const canopen::PowerSourceOutputs& arc_outputs() const { return arc_command_; }

  /// Fault injection.
  void inject_fault(std::size_t axis, std::uint16_t emcy_code, std::uint8_t error_register);
  /// The axis's drive stops answering: a heartbeat loss is reported after consumer_heartbeat_ms.
  void inject_heartbeat_loss(std::size_t axis);
  /// From now on each axis's TPDO of a cycle is lost with probability per_million / 10^6
  /// (the feedback keeps the last position received, fresh = false); 0 ends the loss.
  void set_tpdo_loss(std::uint32_t per_million, std::uint64_t seed);
  /// From now on the feedback reports the drives as they were `cycles` cycles ago
  /// (0 to kMaxDelayCycles; late TPDOs, still fresh).
  void set_feedback_delay(std::uint32_t cycles);
  /// The axis stops following its targets (a jammed axis, a drive that lost its loop): the
  /// master's following-error check has to find it.
  void inject_stall(std::size_t axis);
  /// An error frame of the given CAN error class (e.g. CAN_ERR_BUSOFF) queued as a bus error;
  /// the drives, no longer hearing the master, quick-stop by their own heartbeat consumer.
  void inject_bus_error(std::uint32_t error_class);
  /// Every cycle() from now on fails with TransportError (the interface went away).
  void fail_transport();
  /// largest feedback delay set_feedback_delay() accepts [cycles]
  static constexpr std::uint32_t kMaxDelayCycles = 7;
  /// Simulated time [ns].
  std::int64_t now_ns() const { return now_ns_; }
  /// The CiA 402 state of an axis's drive (0 <= axis < kAxes).
  canopen::Cia402State axis_state(std::size_t axis) const { return axes_[axis].state; }

 private:
  struct Axis {
    double position_rad = 0.0;  // continuous model state
    std::int32_t counts = 0;
    std::int32_t target_counts = 0;
    canopen::Cia402State state = canopen::Cia402State::SwitchOnDisabled;
    bool silent = false;
    std::int64_t silent_since_ns = 0;
    bool lost = false;
    bool fault = false;
    bool stalled = false;
    std::int32_t reported_counts = 0;  // the last TPDO the master received
  };
  bool tpdo_lost();
  void push(const FaultEvent& e);
  void step_axis(std::size_t i, double target_rad, bool follow);

  SimConfig cfg_;
  std::array<Axis, kAxes> axes_{};
  SimPowerSource source_;
  canopen::PowerSourceOutputs arc_command_{};
  bool up_ = false;
  bool stopping_ = false;
  bool disabled_ = false;
  bool transport_failed_ = false;
  std::int64_t now_ns_ = 0;
  std::uint32_t tpdo_loss_per_million_ = 0;
  std::uint64_t rng_ = 0x9E3779B97F4A7C15ULL;
  std::uint32_t delay_cycles_ = 0;
  // The drives' counts of the last kMaxDelayCycles + 1 cycles, newest at history_head_.
  std::array<std::array<std::int32_t, kAxes>, kMaxDelayCycles + 1> history_{};
  std::size_t history_head_ = 0;
  BusCounters counters_{};
  FaultQueue faults_;
};

}  // namespace arcsym::hal::sim
