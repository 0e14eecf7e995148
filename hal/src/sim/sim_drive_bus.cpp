#include "arcsym/hal/sim/sim_drive_bus.hpp"

#include <cmath>

namespace arcsym::hal::sim {

using canopen::Cia402State;

SimDriveBus::SimDriveBus(const SimConfig& cfg) : cfg_(cfg), source_(cfg.power_source_model) {
  for (std::size_t i = 0; i < kAxes; ++i) {
    const CountResult c = joint_to_counts(cfg_.joints[i], cfg_.initial_rad[i]);
    axes_[i].counts = c.counts;
    axes_[i].target_counts = c.counts;
    axes_[i].position_rad = counts_to_joint(cfg_.joints[i], c.counts);
    axes_[i].reported_counts = c.counts;
    for (auto& h : history_) h[i] = c.counts;
  }
}

void SimDriveBus::push(const FaultEvent& e) {
  if (!faults_.push(e)) ++counters_.faults_dropped;
}

bool SimDriveBus::next_fault(FaultEvent& out) {
  return faults_.pop(out);
}

BusStatus SimDriveBus::bring_up() {
  now_ns_ += std::int64_t{cfg_.bring_up_cycles} * cfg_.cycle_ns;
  for (Axis& a : axes_) {
    if (a.silent) return BusStatus::Timeout;
    a.fault = false;
    a.state = Cia402State::OperationEnabled;
    a.target_counts = a.counts;
  }
  up_ = true;
  stopping_ = disabled_ = false;
  return BusStatus::Ok;
}

void SimDriveBus::inject_fault(std::size_t axis, std::uint16_t code, std::uint8_t reg) {
  if (axis >= kAxes) return;
  axes_[axis].state = Cia402State::Fault;
  axes_[axis].fault = true;
  ++counters_.emcy_received;
  push({FaultKind::Emcy, std::uint8_t(axis), cfg_.node_ids[axis], code, reg, 0, now_ns_});
}

void SimDriveBus::inject_heartbeat_loss(std::size_t axis) {
  if (axis >= kAxes || axes_[axis].silent) return;
  axes_[axis].silent = true;
  axes_[axis].silent_since_ns = now_ns_;
}

void SimDriveBus::set_tpdo_loss(std::uint32_t per_million, std::uint64_t seed) {
  tpdo_loss_per_million_ = per_million;
  rng_ = seed | 1U;  // xorshift needs a non-zero state
}

bool SimDriveBus::tpdo_lost() {
  if (tpdo_loss_per_million_ == 0) return false;
  rng_ ^= rng_ << 13;
  rng_ ^= rng_ >> 7;
  rng_ ^= rng_ << 17;
  return rng_ % 1'000'000U < tpdo_loss_per_million_;
}

void SimDriveBus::set_feedback_delay(std::uint32_t cycles) {
  delay_cycles_ = cycles > kMaxDelayCycles ? kMaxDelayCycles : cycles;
}

void SimDriveBus::inject_stall(std::size_t axis) {
  if (axis < kAxes) axes_[axis].stalled = true;
}

void SimDriveBus::inject_bus_error(std::uint32_t error_class) {
  ++counters_.error_frames;
  stopping_ = true;  // the drives' own consumer: no master heartbeat gets through
  push({FaultKind::BusError, 0xFF, 0, 0, 0, error_class, now_ns_});
}

void SimDriveBus::fail_transport() {
  transport_failed_ = true;
  stopping_ = true;
}

void SimDriveBus::step_axis(std::size_t i, double target_rad, bool follow) {
  Axis& a = axes_[i];
  const double dt = static_cast<double>(cfg_.cycle_ns) * 1e-9;
  if (follow) {
    double step = target_rad - a.position_rad;
    if (cfg_.tau_s > 0.0) step *= 1.0 - std::exp(-dt / cfg_.tau_s);
    const double vmax = cfg_.max_velocity_rad_s[i] * dt;
    if (step > vmax) step = vmax;
    if (step < -vmax) step = -vmax;
    a.position_rad += step;
  }
  a.counts = joint_to_counts(cfg_.joints[i], a.position_rad).counts;
}

BusStatus SimDriveBus::cycle(const JointVector& targets_rad, CycleFeedback& out) {
  if (!up_) return BusStatus::NotReady;
  now_ns_ += cfg_.cycle_ns;
  if (transport_failed_) {
    // Nothing reaches the master; the drives, quick-stopped by their consumer, hold.
    for (std::size_t i = 0; i < kAxes; ++i) {
      Axis& a = axes_[i];
      if (a.state == Cia402State::OperationEnabled) a.state = Cia402State::QuickStopActive;
      step_axis(i, 0.0, false);
      AxisFeedback& f = out.axes[i];
      f.position_counts = a.reported_counts;
      f.position_rad = counts_to_joint(cfg_.joints[i], a.reported_counts);
      f.state = a.state;
      f.fresh = false;
    }
    ++counters_.cycles;
    return BusStatus::TransportError;
  }
  const std::int64_t limit = std::int64_t{cfg_.consumer_heartbeat_ms} * 1'000'000;
  bool any = false;
  for (std::size_t i = 0; i < kAxes; ++i) {
    Axis& a = axes_[i];
    if (a.silent && !a.lost && now_ns_ - a.silent_since_ns > limit) {
      a.lost = true;
      ++counters_.heartbeat_losses;
      push({FaultKind::HeartbeatLost, std::uint8_t(i), cfg_.node_ids[i], 0, 0, 0, now_ns_});
    }
    any = any || a.fault || a.lost;
  }
  if (any && cfg_.quick_stop_on_fault) stopping_ = true;
  out.any_fault = false;
  for (std::size_t i = 0; i < kAxes; ++i) {
    Axis& a = axes_[i];
    const bool enabled = a.state == Cia402State::OperationEnabled;
    if (stopping_ && enabled) a.state = Cia402State::QuickStopActive;
    if (disabled_ && !a.fault) a.state = Cia402State::ReadyToSwitchOn;
    const bool follow = a.state == Cia402State::OperationEnabled && !a.silent;
    if (follow) {
      const CountResult c = joint_to_counts(cfg_.joints[i], targets_rad[i]);
      if (c.in_range) a.target_counts = c.counts;
    }
    step_axis(i, counts_to_joint(cfg_.joints[i], a.target_counts), follow && !a.stalled);
  }
  // Feedback: the drives' counts `delay_cycles_` cycles ago, unless this cycle's TPDO is lost.
  history_head_ = (history_head_ + 1) % history_.size();
  for (std::size_t i = 0; i < kAxes; ++i) history_[history_head_][i] = axes_[i].counts;
  const std::size_t delayed = (history_head_ + history_.size() - delay_cycles_) % history_.size();
  for (std::size_t i = 0; i < kAxes; ++i) {
    Axis& a = axes_[i];
    const bool lost_now = !a.silent && tpdo_lost();
    if (!a.silent && !lost_now) a.reported_counts = history_[delayed][i];
    AxisFeedback& f = out.axes[i];
    f.position_counts = a.reported_counts;
    f.position_rad = counts_to_joint(cfg_.joints[i], a.reported_counts);
    f.target_counts = a.target_counts;
    f.state = a.state;
    f.statusword = canopen::statusword_state_bits(a.state) | canopen::statusword::kVoltageEnabled;
    f.fault = a.fault || a.lost;
    f.lost = a.lost;
    f.fresh = !a.silent && !lost_now;
    if (!f.fresh) ++counters_.tpdo_missing;
    out.any_fault = out.any_fault || f.fault;
  }
  // The power source acts on its outputs at the SYNC, as on the bus; nothing while disabled.
  out.arc = ArcFeedback{};
  if (cfg_.power_source) {
    const canopen::PowerSourceInputs in =
        source_.step(disabled_ ? canopen::PowerSourceOutputs{} : arc_command_, now_ns_, true);
    out.arc.present = true;
    out.arc.fresh = true;
    out.arc.established = (in.digital & canopen::arc_in::kEstablished) != 0;
    out.arc.ready = (in.digital & canopen::arc_in::kReady) != 0;
    out.arc.fault = (in.digital & canopen::arc_in::kFault) != 0;
    out.arc.current_a = in.current_a;
  }
  out.cycle = counters_.cycles++;
  return out.any_fault ? BusStatus::Fault : BusStatus::Ok;
}

BusStatus SimDriveBus::quick_stop() {
  if (!up_) return BusStatus::NotReady;
  stopping_ = true;
  return BusStatus::Ok;
}

BusStatus SimDriveBus::disable() {
  if (!up_) return BusStatus::NotReady;
  disabled_ = true;
  return BusStatus::Ok;
}

}  // namespace arcsym::hal::sim
