#include "arcsym/hal/canopen/master.hpp"

#include <cstdio>
#include <optional>

namespace arcsym::hal::canopen {
namespace {

bool has_bit(std::uint8_t mask, std::size_t i) {
  return (mask >> i) & 1u;
}

bool is_fault_state(Cia402State s) {
  return s == Cia402State::Fault || s == Cia402State::FaultReactionActive;
}

const DriveIdentity kNoIdentity{};

bool has_limits(const DriveSetup& d) {
  return d.min_position_counts < d.max_position_counts;
}

// The axis a fault event names: 0xFF for a node that is no axis (the power source).
std::uint8_t bus_axis(std::size_t axis) {
  return axis < kAxes ? static_cast<std::uint8_t>(axis) : std::uint8_t{0xFF};
}

bool outside_limits(const DriveSetup& d, std::int32_t counts) {
  return has_limits(d) && (counts < d.min_position_counts || counts > d.max_position_counts);
}

// Where a drive is held when the master, not the cycle, picks its target (enabling, quick stop,
// disable): its own position, but never beyond its software limits, whatever a TPDO claims.
std::int32_t hold_target(const DriveSetup& d, std::int32_t actual) {
  if (!has_limits(d)) return actual;
  return actual < d.min_position_counts   ? d.min_position_counts
         : actual > d.max_position_counts ? d.max_position_counts
                                          : actual;
}

}  // namespace

CanopenMaster::CanopenMaster(FrameTransport& transport, Clock& clock, const MasterConfig& cfg)
    : tx_(transport), clock_(clock), cfg_(cfg) {
  axis_of_node_.fill(-1);
  for (std::size_t i = 0; i < kAxes; ++i) {
    Axis& a = axes_[i];
    a.id = cfg_.node_ids[i];
    a.present = has_bit(cfg_.axis_mask, i) && valid_node_id(cfg_.node_ids[i]);
    if (!a.present) continue;
    axis_of_node_[a.id] = static_cast<std::int8_t>(i);
    const char* why = "";
    cia402_pdos(cfg_.drives[i], a.pdos, why);  // validate() reports a bad mapping
  }
  source_.id = cfg_.power_source_node;
  source_.present = valid_node_id(source_.id) && axis_of_node_[source_.id] < 0;
  if (source_.present) axis_of_node_[source_.id] = kSourceSlot;
  FrameClass traffic[kMaxTrafficClasses];
  const std::size_t n = master_traffic(cfg_, traffic);
  load_ = compute_bus_load(bus_load_config(), std::span<const FrameClass>(traffic, n));
}

BusLoadConfig CanopenMaster::bus_load_config() const {
  return canopen::bus_load_config(cfg_);
}

const DriveIdentity& CanopenMaster::identity(std::size_t axis) const {
  return axis < kAxes && axes_[axis].present ? axes_[axis].setup.identity() : kNoIdentity;
}

BusStatus CanopenMaster::validate() const {
  if (!check_master_config(cfg_, failure_, sizeof failure_)) return BusStatus::ConfigError;
  if (!load_.acceptable) {
    format_bus_load(bus_load_config(), load_, failure_, sizeof failure_);
    return BusStatus::BusLoadTooHigh;
  }
  return BusStatus::Ok;
}

BusStatus CanopenMaster::fail(BusStatus s) {
  mode_ = Mode::Idle;
  return s;
}

void CanopenMaster::send(const Frame& f) {
  switch (tx_.send(f)) {
    case TxResult::Sent:
      ++counters_.frames_sent;
      break;
    case TxResult::WouldBlock:
      ++counters_.frames_unsent;
      break;
    case TxResult::Error:
      transport_failed_ = true;
      break;
  }
}

void CanopenMaster::send_heartbeat(std::int64_t now) {
  Frame f{};
  if (heartbeat_.poll(now, f)) send(f);
}

void CanopenMaster::push_fault(const FaultEvent& e) {
  if (!faults_.push(e)) ++counters_.faults_dropped;
}

bool CanopenMaster::next_fault(FaultEvent& out) {
  return faults_.pop(out);
}

BusCounters CanopenMaster::counters() const {
  BusCounters c = counters_;
  const TransportCounters t = tx_.counters();
  c.rx_dropped = t.rx_dropped - tx_base_.rx_dropped;
  return c;
}

BusStatus CanopenMaster::bring_up() {
  BusStatus s = begin_bring_up();
  if (s != BusStatus::NotReady) return s;
  // Hard bound on top of step_bring_up's own deadline check.
  const std::int64_t max_steps = cfg_.bring_up_timeout_ns / cfg_.bring_up_poll_ns + 2;
  std::int64_t t = clock_.now_ns();
  for (std::int64_t i = 0; i < max_steps; ++i) {
    s = step_bring_up();
    if (s != BusStatus::NotReady) return s;
    t += cfg_.bring_up_poll_ns;
    clock_.sleep_until_ns(t);
  }
  std::snprintf(failure_, sizeof failure_, "bring-up: step bound exhausted");
  return fail(BusStatus::Timeout);
}

BusStatus CanopenMaster::begin_bring_up() {
  failure_[0] = '\0';
  if (BusStatus v = validate(); v != BusStatus::Ok) return fail(v);
  const std::int64_t now = clock_.now_ns();
  tx_base_ = tx_.counters();
  transport_failed_ = false;
  config_failure_ = BusStatus::Ok;
  for (std::size_t i = 0; i < kAxes; ++i) {
    Axis& a = axes_[i];
    const std::uint8_t id = a.id;
    const bool present = a.present;
    const Cia402Pdos pdos = a.pdos;
    a = Axis{};
    a.id = id;
    a.present = present;
    a.pdos = pdos;
    if (!present) continue;
    a.sdo.init(id, cfg_.sdo_timeout_ns, cfg_.sdo_attempts);
    a.setup.begin(cfg_, i);
  }
  {
    const std::uint8_t id = source_.id;
    const bool present = source_.present;
    source_ = Axis{};
    source_.id = id;
    source_.present = present;
    arc_command_ = PowerSourceOutputs{};
    arc_inputs_ = PowerSourceInputs{};
    arc_emcy_ = 0;
    if (present) {
      source_.sdo.init(id, cfg_.sdo_timeout_ns, cfg_.sdo_attempts);
      source_.setup.begin_power_source(cfg_);
    }
  }
  mode_ = Mode::BringUp;
  phase_ = Phase::Boot;
  phase_start_ns_ = now;
  deadline_ns_ = now + cfg_.bring_up_timeout_ns;
  // Flush what queued before we started (stale answers from an earlier session).
  Frame f{};
  for (std::size_t i = 0; i < 4 * cfg_.max_rx_per_call; ++i)
    if (tx_.receive(f) != RxResult::Frame) break;
  // Reset Node puts every drive into a known state (Switch On Disabled, default objects);
  // the drive keeps its position (absolute encoder) and announces itself with boot-up.
  for (const Axis& a : axes_)
    if (a.present) send(encode_nmt(NmtCommand::ResetNode, a.id));
  if (source_.present) send(encode_nmt(NmtCommand::ResetNode, source_.id));
  // From now on the master is alive on the bus; the drives start watching once bring-up
  // has written their consumer (0x1016) and they have heard the first heartbeat after it.
  heartbeat_.stop();
  if (cfg_.master_heartbeat_ms > 0)
    heartbeat_.start(cfg_.master_node_id, cfg_.master_heartbeat_ms, now);
  send_heartbeat(now);
  return transport_failed_ ? fail(BusStatus::TransportError) : BusStatus::NotReady;
}

bool CanopenMaster::configure(Axis& a, std::size_t axis, std::int64_t now) {
  if (config_failure_ != BusStatus::Ok || a.configured) return config_failure_ == BusStatus::Ok;
  Frame out{};
  switch (a.setup.advance(a.sdo, now, out, failure_, sizeof failure_)) {
    case DriveBringUp::Progress::Sent:
      send(out);
      return true;
    case DriveBringUp::Progress::Waiting:
      return true;
    case DriveBringUp::Progress::Complete:
      a.configured = true;
      return true;
    case DriveBringUp::Progress::Aborted:
      push_fault({FaultKind::SdoAbort, bus_axis(axis), a.id, 0, 0, a.sdo.abort_code(), now});
      config_failure_ = BusStatus::ConfigError;
      return false;
    case DriveBringUp::Progress::TimedOut:
      push_fault({FaultKind::SdoTimeout, bus_axis(axis), a.id, 0, 0,
                  (std::uint32_t{a.sdo.index()} << 8) | a.sdo.subindex(), now});
      config_failure_ = BusStatus::Timeout;
      return false;
    case DriveBringUp::Progress::Refused:
      config_failure_ = BusStatus::ConfigError;
      return false;
  }
  return false;
}

/// Bring-up's deadline passed: the failure names the phase and the last drive not yet in
/// Operation Enabled (and whether it ever sent a TPDO). Returns fail(Timeout).
BusStatus CanopenMaster::fail_bring_up_timeout() {
  int stuck = -1;
  for (std::size_t i = 0; i < kAxes; ++i)
    if (axes_[i].present && axes_[i].state != Cia402State::OperationEnabled) stuck = int(i);
  const Axis* a = stuck >= 0 ? &axes_[std::size_t(stuck)] : nullptr;
  std::snprintf(failure_, sizeof failure_,
                "bring-up timed out in phase %d; node %d last state %s%s", int(phase_),
                a ? a->id : 0, a ? to_string(a->state) : "-",
                a && !a->tpdo_seen && phase_ == Phase::Enable ? " (no TPDO received)" : "");
  return fail(BusStatus::Timeout);
}

/// Boot phase: waits until every node announced boot-up (or boot_wait_ns passed: a node that
/// does not announce it may still be there; SDO 0x1000 decides), then starts each node's
/// bring-up script. nullopt: on to the Configure phase in this step; else the step's result.
std::optional<BusStatus> CanopenMaster::step_boot(std::int64_t now) {
  bool all = true;
  for (const Axis& a : axes_) all = all && (!a.present || a.heartbeat.booted());
  all = all && (!source_.present || source_.heartbeat.booted());
  // A drive that does not announce boot-up may still be there; SDO 0x1000 decides.
  if (!all && now - phase_start_ns_ < cfg_.boot_wait_ns) return BusStatus::NotReady;
  phase_ = Phase::Configure;
  for (std::size_t i = 0; i < kAxes; ++i)
    if (axes_[i].present && !configure(axes_[i], i, now)) return fail(config_failure_);
  if (source_.present && !configure(source_, kAxes, now)) return fail(config_failure_);
  return std::nullopt;
}

/// Configure phase: runs every node's bring-up script (SDO retries included) as far as it can
/// go now; once all are done, starts the nodes (NMT Start) and the SYNCs. nullopt: on to the
/// Enable phase in this step; else the step's result.
std::optional<BusStatus> CanopenMaster::step_configure(std::int64_t now) {
  bool all_done = true;
  for (std::size_t i = 0; i < kAxes; ++i) {
    Axis& a = axes_[i];
    if (!a.present) continue;
    Frame retry{};
    if (a.sdo.poll(now, retry)) send(retry);
    if (!configure(a, i, now)) return fail(config_failure_);
    all_done = all_done && a.configured;
  }
  if (source_.present) {
    Frame retry{};
    if (source_.sdo.poll(now, retry)) send(retry);
    if (!configure(source_, kAxes, now)) return fail(config_failure_);
    all_done = all_done && source_.configured;
  }
  if (!all_done) return BusStatus::NotReady;
  for (const Axis& a : axes_)
    if (a.present) send(encode_nmt(NmtCommand::Start, a.id));
  if (source_.present) send(encode_nmt(NmtCommand::Start, source_.id));
  phase_ = Phase::Enable;
  next_sync_ns_ = now;
  return std::nullopt;
}

/// Enable phase, once per cycle: fails on a lost heartbeat or a drive outside its limits, else
/// steps each drive's controlword toward Operation Enabled, holding it where it is, and sends
/// the process data; done once every drive is enabled and heard and the power source sends.
/// nullopt: the step goes on (NotReady); else its result (Ok once running).
std::optional<BusStatus> CanopenMaster::step_enable(std::int64_t now) {
  check_heartbeats(now);
  for (const Axis& a : axes_) {
    if (a.present && a.heartbeat.lost()) {
      std::snprintf(failure_, sizeof failure_, "node %u: heartbeat lost during bring-up", a.id);
      return fail(BusStatus::Fault);
    }
  }
  if (source_.present && source_.heartbeat.lost()) {
    std::snprintf(failure_, sizeof failure_,
                  "node %u (power source): heartbeat lost during bring-up", source_.id);
    return fail(BusStatus::Fault);
  }
  if (now < next_sync_ns_) return BusStatus::NotReady;
  next_sync_ns_ += cfg_.cycle_ns;
  if (next_sync_ns_ <= now) next_sync_ns_ = now + cfg_.cycle_ns;  // do not burst to catch up
  bool all_enabled = true;
  for (std::size_t i = 0; i < kAxes; ++i) {
    Axis& a = axes_[i];
    if (!a.present) continue;
    if (!a.tpdo_seen) {
      a.cw = controlword::kDisableVoltage;
      all_enabled = false;
      continue;
    }
    // Holding a drive where it is must not mean commanding it beyond its limits (an arm moved
    // there by hand, or a corrupt TPDO): it is not enabled at all.
    const DriveSetup& d = cfg_.drives[i];
    if (outside_limits(d, a.actual)) {
      std::snprintf(failure_, sizeof failure_,
                    "node %u: position %ld counts is outside its limits [%ld, %ld]: not enabled",
                    a.id, long{a.actual}, long{d.min_position_counts}, long{d.max_position_counts});
      return fail(BusStatus::Fault);
    }
    const bool enabled = a.state == Cia402State::OperationEnabled;
    // Hold the drive where it is until it is enabled; once enabled keep that hold target.
    if (!enabled) a.target = a.actual;
    a.cw = controlword_toward_enabled(a.state, a.cw);
    all_enabled = all_enabled && enabled && a.heartbeat.seen();
  }
  // The power source is up once it sends its process data and its heartbeat.
  if (source_.present) all_enabled = all_enabled && source_.tpdo_seen && source_.heartbeat.seen();
  if (all_enabled) {
    enter_running();
    return BusStatus::Ok;
  }
  send_process_data(nullptr, now);
  return std::nullopt;
}

/// Bring-up done: the master runs, and the faults and EMCYs of the resets during bring-up are
/// forgotten; the feedback is filled from the last process data.
void CanopenMaster::enter_running() {
  phase_ = Phase::Done;
  mode_ = Mode::Running;
  for (Axis& a : axes_) {  // resets during bring-up
    a.fault = false;
    a.emcy.reset();
  }
  source_.fault = false;
  source_.emcy.reset();
  arc_emcy_ = 0;
  fill_feedback();
}

BusStatus CanopenMaster::step_bring_up() {
  if (mode_ != Mode::BringUp) return BusStatus::NotReady;
  const std::int64_t now = clock_.now_ns();
  send_heartbeat(now);
  drain(now);
  if (config_failure_ != BusStatus::Ok) return fail(config_failure_);  // abort or bad value
  if (transport_failed_) return fail(BusStatus::TransportError);
  if (now > deadline_ns_) return fail_bring_up_timeout();
  if (phase_ == Phase::Boot)
    if (const std::optional<BusStatus> s = step_boot(now)) return *s;
  if (phase_ == Phase::Configure)
    if (const std::optional<BusStatus> s = step_configure(now)) return *s;
  if (phase_ == Phase::Enable)
    if (const std::optional<BusStatus> s = step_enable(now)) return *s;
  return transport_failed_ ? fail(BusStatus::TransportError) : BusStatus::NotReady;
}

void CanopenMaster::drain(std::int64_t now) {
  for (Axis& a : axes_) a.fresh = false;
  source_.fresh = false;
  Frame f{};
  std::size_t i = 0;
  for (; i < cfg_.max_rx_per_call; ++i) {
    const RxResult r = tx_.receive(f);
    if (r == RxResult::Empty) return;
    if (r == RxResult::Error) {
      transport_failed_ = true;
      return;
    }
    ++counters_.frames_received;
    handle(f, now);
  }
  ++counters_.rx_drain_limit_hits;  // more may be queued; the next call continues
}

void CanopenMaster::handle(const Frame& f, std::int64_t now) {
  if (f.can_id & CAN_ERR_FLAG) {
    ++counters_.error_frames;
    // Bus-off stops all traffic: a fault of the bus. Other error classes are counted only.
    if (f.can_id & CAN_ERR_BUSOFF) {
      push_fault({FaultKind::BusError, 0xFF, 0, 0, 0, f.can_id & CAN_ERR_MASK, now});
    }
    return;
  }
  if (!is_standard_data_frame(f)) {
    ++counters_.rx_ignored;
    return;
  }
  const CobInfo c = classify_cob_id(f.can_id & CAN_SFF_MASK);
  const int axis = c.node <= kMaxNodeId ? axis_of_node_[c.node] : -1;
  if (axis < 0) {
    ++counters_.rx_ignored;
    return;
  }
  // Slot kAxes is the power source: the same services as a drive's, with its own process data
  // and its faults kept for the arc instead of queued as a drive's.
  const std::size_t slot = std::size_t(axis);
  Axis& a = slot == kAxes ? source_ : axes_[slot];
  switch (c.function) {
    case CobFunction::Tpdo1:
      if (slot == kAxes) {
        handle_source_tpdo(a, f);
      } else {
        handle_tpdo(a, f);
      }
      break;
    case CobFunction::Emcy:
      handle_emcy(a, slot, f, now);
      break;
    case CobFunction::Heartbeat:
      handle_heartbeat(a, slot, f, now);
      break;
    case CobFunction::SdoTx:
      handle_sdo(a, slot, f, now);
      break;
    default:
      ++counters_.rx_ignored;
      break;
  }
}

void CanopenMaster::handle_source_tpdo(Axis& a, const Frame& f) {
  PowerSourceInputs in{};
  if (decode_power_source_tpdo(f, a.id, in) != DecodeStatus::Ok) {
    ++counters_.rx_ignored;
    return;
  }
  a.tpdo_seen = true;
  a.fresh = true;
  arc_inputs_ = in;
}

void CanopenMaster::handle_tpdo(Axis& a, const Frame& f) {
  std::uint16_t sw = 0;
  std::int32_t actual = 0;
  if (decode_cia402_tpdo(a.pdos, f, a.id, sw, actual) != DecodeStatus::Ok) {
    ++counters_.rx_ignored;
    return;
  }
  a.tpdo_seen = true;
  a.fresh = true;
  a.statusword = sw;
  a.actual = actual;
  a.state = decode_statusword(sw);
}

void CanopenMaster::handle_emcy(Axis& a, std::size_t slot, const Frame& f, std::int64_t now) {
  Emcy e{};
  switch (a.emcy.on_frame(f, e)) {
    case EmcyRx::Malformed:
      ++counters_.rx_ignored;
      return;
    case EmcyRx::Reset:
      ++counters_.emcy_received;
      // The source cleared its error: a new run may start once its fault bit is clear too. A
      // drive's fault stays set: a drive fault ends the run.
      if (slot == kAxes && (mode_ == Mode::Running || mode_ == Mode::QuickStop))
        a.fault = a.heartbeat.lost();
      return;
    case EmcyRx::Error:
      ++counters_.emcy_received;
      a.fault = true;
      if (slot == kAxes) {
        arc_emcy_ = e.error_code;
      } else {
        push_fault(
            {FaultKind::Emcy, std::uint8_t(slot), a.id, e.error_code, e.error_register, 0, now});
      }
      return;
  }
}

void CanopenMaster::handle_heartbeat(Axis& a, std::size_t slot, const Frame& f, std::int64_t now) {
  Heartbeat h{};
  if (decode_heartbeat(f, h) != DecodeStatus::Ok) {
    ++counters_.rx_ignored;
    return;
  }
  // After bring-up a node that is not Operational ignores its RPDOs: it was reset or stopped.
  const bool cycling = mode_ == Mode::Running || mode_ == Mode::QuickStop;
  if (cycling && h.state != NmtState::Operational && !a.fault) {
    a.fault = true;
    if (slot < kAxes)
      push_fault({FaultKind::NmtState, std::uint8_t(slot), a.id, 0, 0,
                  static_cast<std::uint32_t>(h.state), now});
  }
  a.heartbeat.on_heartbeat(h.state, now);
}

void CanopenMaster::handle_sdo(Axis& a, std::size_t axis, const Frame& f, std::int64_t now) {
  if (mode_ != Mode::BringUp || config_failure_ != BusStatus::Ok) {
    ++counters_.rx_ignored;
    return;
  }
  Frame reply{};
  switch (a.sdo.on_frame(f, now, reply)) {
    case SdoRx::Ignored:
      ++counters_.rx_ignored;  // a stale answer to an earlier attempt, or nothing outstanding
      return;
    case SdoRx::Reply:
      send(reply);
      break;
    case SdoRx::Consumed:
      break;
  }
  if (a.sdo.state() == SdoClientState::Done && !a.sdo.is_upload() && a.sdo.index() == 0x1017) {
    // Producer heartbeat configured: from now on its absence is a loss.
    a.heartbeat.arm(now);
  }
  configure(a, axis, now);
}

void CanopenMaster::check_heartbeats(std::int64_t now) {
  const std::int64_t limit = std::int64_t{cfg_.consumer_heartbeat_ms} * 1'000'000;
  for (std::size_t i = 0; i < kAxes; ++i) {
    Axis& a = axes_[i];
    std::int64_t silence = 0;
    if (!a.present || !a.heartbeat.expired(now, limit, silence)) continue;
    a.fault = true;
    ++counters_.heartbeat_losses;
    push_fault({FaultKind::HeartbeatLost, std::uint8_t(i), a.id, 0, 0,
                static_cast<std::uint32_t>(silence / 1000), now});
  }
  std::int64_t silence = 0;
  if (source_.present && source_.heartbeat.expired(now, limit, silence)) {
    source_.fault = true;
    ++counters_.heartbeat_losses;
  }
}

void CanopenMaster::check_drive_faults(std::int64_t now) {
  for (std::size_t i = 0; i < kAxes; ++i) {
    Axis& a = axes_[i];
    if (!a.present || a.fault || !a.fresh) continue;
    // The statusword says Fault but no EMCY told us (lost, or the drive does not send one);
    // or, while the master commands Enable Operation, the drive is no longer enabled: it
    // switched itself off (or took the controlword for something else).
    const bool dropped = mode_ == Mode::Running && a.state != Cia402State::OperationEnabled;
    if (!is_fault_state(a.state) && !dropped) continue;
    a.fault = true;
    push_fault({FaultKind::DriveFault, std::uint8_t(i), a.id, 0, 0, a.statusword, now});
  }
}

bool CanopenMaster::any_fault() const {
  for (const Axis& a : axes_)
    if (a.present && (a.fault || a.heartbeat.lost())) return true;
  return false;
}

void CanopenMaster::send_process_data(const JointVector* targets, std::int64_t now) {
  for (std::size_t i = 0; i < kAxes; ++i) {
    Axis& a = axes_[i];
    if (!a.present) continue;
    if (mode_ == Mode::Running) {
      a.cw = controlword::kEnableOperation;
      if (targets != nullptr) {
        const CountResult c = joint_to_counts(cfg_.joints[i], (*targets)[i]);
        // An unrepresentable target (NaN, overflow) is not sent: the drive keeps the last.
        if (c.in_range) a.target = c.counts;
      }
    } else if (mode_ == Mode::QuickStop) {
      a.cw = controlword::kQuickStop;
      a.target = hold_target(cfg_.drives[i], a.actual);
    } else if (mode_ == Mode::Disabled) {
      a.cw = controlword::kShutdown;
      a.target = hold_target(cfg_.drives[i], a.actual);
    }
    send(encode_cia402_rpdo(a.pdos, a.id, a.cw, a.target));
  }
  // The power source does what the controller asked, but nothing while disabled or before
  // bring-up has finished (the outputs must not switch the arc on as a side effect of enabling).
  if (source_.present) {
    const bool live = mode_ == Mode::Running || mode_ == Mode::QuickStop;
    send(encode_power_source_rpdo(source_.id, live ? arc_command_ : PowerSourceOutputs{}));
  }
  send(encode_sync());
  send_heartbeat(now);
}

void CanopenMaster::fill_feedback() {
  feedback_.any_fault = false;
  for (std::size_t i = 0; i < kAxes; ++i) {
    const Axis& a = axes_[i];
    AxisFeedback& f = feedback_.axes[i];
    if (!a.present) {
      f = AxisFeedback{};
      continue;
    }
    f.position_counts = a.actual;
    f.position_rad = counts_to_joint(cfg_.joints[i], a.actual);
    f.target_counts = a.target;
    f.statusword = a.statusword;
    f.state = a.state;
    f.lost = a.heartbeat.lost();
    f.fault = a.fault || f.lost || is_fault_state(a.state);
    f.fresh = a.fresh;
    feedback_.any_fault = feedback_.any_fault || f.fault;
  }
  ArcFeedback& arc = feedback_.arc;
  arc = ArcFeedback{};
  if (source_.present) {
    arc.present = true;
    arc.lost = source_.heartbeat.lost();
    arc.fresh = source_.fresh;
    arc.established = (arc_inputs_.digital & arc_in::kEstablished) != 0 && !arc.lost;
    arc.ready = (arc_inputs_.digital & arc_in::kReady) != 0 && !arc.lost;
    arc.fault = source_.fault || arc.lost || (arc_inputs_.digital & arc_in::kFault) != 0;
    arc.emcy_code = arc_emcy_;
    arc.current_a = arc_inputs_.current_a;
  }
  feedback_.cycle = counters_.cycles;
}

BusStatus CanopenMaster::cycle(const JointVector& targets_rad, CycleFeedback& out) {
  if (mode_ == Mode::Idle || mode_ == Mode::BringUp) return BusStatus::NotReady;
  const std::int64_t now = clock_.now_ns();
  drain(now);
  check_heartbeats(now);
  check_drive_faults(now);
  if (counters_.cycles > 0)
    for (const Axis& a : axes_)
      if (a.present && !a.fresh) ++counters_.tpdo_missing;
  if (mode_ == Mode::Running && cfg_.quick_stop_on_fault && any_fault()) mode_ = Mode::QuickStop;
  send_process_data(&targets_rad, now);
  ++counters_.cycles;
  fill_feedback();
  out = feedback_;
  if (transport_failed_) return BusStatus::TransportError;
  return any_fault() ? BusStatus::Fault : BusStatus::Ok;
}

BusStatus CanopenMaster::quick_stop() {
  if (mode_ == Mode::Idle || mode_ == Mode::BringUp) return BusStatus::NotReady;
  mode_ = Mode::QuickStop;
  send_process_data(nullptr, clock_.now_ns());
  return transport_failed_ ? BusStatus::TransportError : BusStatus::Ok;
}

BusStatus CanopenMaster::disable() {
  if (mode_ == Mode::Idle) return BusStatus::NotReady;
  mode_ = Mode::Disabled;
  send_process_data(nullptr, clock_.now_ns());
  return transport_failed_ ? BusStatus::TransportError : BusStatus::Ok;
}

}  // namespace arcsym::hal::canopen
