#include "arcsym/hal/canopen/master.hpp"

#include <bit>
#include <cstdio>

namespace arcsym::hal::canopen {
namespace {

// What a configuration step writes or expects.
enum class Value : std::uint8_t { None, CspMode, InterpValue, InterpExponent, Window, Heartbeat };

struct SdoStep {
  SdoKind kind;
  std::uint16_t index;
  std::uint8_t subindex;
  std::uint8_t size;
  Value value;
  std::uint32_t expect_mask;  // uploads: (data & mask) must equal expect
  std::uint32_t expect;
};

constexpr std::uint8_t kCspMode = 8;

constexpr SdoStep kScript[] = {
    // Device type: low 16 bits are the profile number, 402 = 0x0192.
    {SdoKind::UploadRequest, 0x1000, 0, 4, Value::None, 0xFFFF, 0x0192},
    {SdoKind::DownloadRequest, 0x6060, 0, 1, Value::CspMode, 0, 0},
    {SdoKind::DownloadRequest, 0x60C2, 1, 1, Value::InterpValue, 0, 0},
    {SdoKind::DownloadRequest, 0x60C2, 2, 1, Value::InterpExponent, 0, 0},
    {SdoKind::DownloadRequest, 0x6065, 0, 4, Value::Window, 0, 0},
    {SdoKind::DownloadRequest, 0x1017, 0, 2, Value::Heartbeat, 0, 0},
    {SdoKind::UploadRequest, 0x6061, 0, 1, Value::None, 0xFF, kCspMode},
};
constexpr std::uint8_t kScriptLength = sizeof(kScript) / sizeof(kScript[0]);

bool has_bit(std::uint8_t mask, std::size_t i) {
  return (mask >> i) & 1u;
}

bool is_fault_state(Cia402State s) {
  return s == Cia402State::Fault || s == Cia402State::FaultReactionActive;
}

}  // namespace

bool interpolation_period(std::int64_t period_ns, std::uint8_t& value, std::int8_t& exponent) {
  std::int64_t unit = 1'000'000;  // 10^-3 s
  for (std::int8_t e = -3; e >= -6; --e, unit /= 10) {
    if (period_ns % unit == 0 && period_ns / unit >= 1 && period_ns / unit <= 255) {
      value = static_cast<std::uint8_t>(period_ns / unit);
      exponent = e;
      return true;
    }
  }
  return false;
}

CanopenMaster::CanopenMaster(FrameTransport& transport, Clock& clock, const MasterConfig& cfg)
    : tx_(transport), clock_(clock), cfg_(cfg) {
  axis_of_node_.fill(-1);
  for (std::size_t i = 0; i < kAxes; ++i) {
    nodes_[i].id = cfg_.node_ids[i];
    nodes_[i].present = has_bit(cfg_.axis_mask, i) && valid_node_id(cfg_.node_ids[i]);
    if (nodes_[i].present) axis_of_node_[cfg_.node_ids[i]] = static_cast<std::int8_t>(i);
  }
  FrameClass traffic[4];
  const std::size_t n = drive_bus_traffic(
      static_cast<std::size_t>(std::popcount(static_cast<unsigned>(cfg_.axis_mask & 0x3F))),
      std::int64_t{cfg_.producer_heartbeat_ms} * 1'000'000, traffic, 4);
  load_ = compute_bus_load(bus_load_config(), std::span<const FrameClass>(traffic, n));
}

BusLoadConfig CanopenMaster::bus_load_config() const {
  BusLoadConfig b;
  b.bitrate_bps = cfg_.bitrate_bps;
  b.cycle_ns = cfg_.cycle_ns;
  b.kind = cfg_.bus_kind;
  return b;
}

BusStatus CanopenMaster::validate() const {
  auto bad = [this](const char* why) {
    std::snprintf(failure_, sizeof failure_, "configuration: %s", why);
    return BusStatus::ConfigError;
  };
  std::uint8_t v = 0;
  std::int8_t e = 0;
  if (cfg_.cycle_ns <= 0 || !interpolation_period(cfg_.cycle_ns, v, e))
    return bad("cycle period not representable in 0x60C2 (1..255 x 1 ms/100 us/10 us/1 us)");
  if ((cfg_.axis_mask & 0x3F) == 0) return bad("no axis selected");
  for (std::size_t i = 0; i < kAxes; ++i) {
    if (!has_bit(cfg_.axis_mask, i)) continue;
    if (!valid_node_id(cfg_.node_ids[i])) return bad("node id outside 1..127");
    if (!valid(cfg_.joints[i])) return bad("invalid joint encoder configuration");
    for (std::size_t j = 0; j < i; ++j)
      if (has_bit(cfg_.axis_mask, j) && cfg_.node_ids[j] == cfg_.node_ids[i])
        return bad("two axes share a node id");
  }
  if (cfg_.producer_heartbeat_ms == 0 || cfg_.consumer_heartbeat_ms <= cfg_.producer_heartbeat_ms)
    return bad("consumer heartbeat time must exceed a non-zero producer time");
  if (cfg_.sdo_attempts == 0 || cfg_.sdo_timeout_ns <= 0 || cfg_.bring_up_poll_ns <= 0 ||
      cfg_.max_rx_per_call == 0)
    return bad("SDO timeout, attempts, poll period and drain bound must be positive");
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

void CanopenMaster::push_fault(const FaultEvent& e) {
  if (fault_count_ == kFaultQueue) {
    ++counters_.faults_dropped;
    return;
  }
  faults_[(fault_head_ + fault_count_) % kFaultQueue] = e;
  ++fault_count_;
}

bool CanopenMaster::next_fault(FaultEvent& out) {
  if (fault_count_ == 0) return false;
  out = faults_[fault_head_];
  fault_head_ = (fault_head_ + 1) % kFaultQueue;
  --fault_count_;
  return true;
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
  for (Node& n : nodes_) {
    const std::uint8_t id = n.id;
    const bool present = n.present;
    n = Node{};
    n.id = id;
    n.present = present;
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
  for (const Node& n : nodes_)
    if (n.present) send(encode_nmt(NmtCommand::ResetNode, n.id));
  return transport_failed_ ? fail(BusStatus::TransportError) : BusStatus::NotReady;
}

bool CanopenMaster::sdo_next(Node& n, std::int64_t now) {
  // Skip steps that have nothing to do (no following-error window configured).
  while (n.sdo_step < kScriptLength && kScript[n.sdo_step].value == Value::Window &&
         cfg_.following_error_window == 0)
    ++n.sdo_step;
  if (n.sdo_step >= kScriptLength) return true;
  const SdoStep& st = kScript[n.sdo_step];
  std::uint8_t iv = 0;
  std::int8_t ie = 0;
  interpolation_period(cfg_.cycle_ns, iv, ie);
  Sdo s{};
  s.kind = st.kind;
  s.node = n.id;
  s.index = st.index;
  s.subindex = st.subindex;
  s.size = st.size;
  switch (st.value) {
    case Value::None:
      break;
    case Value::CspMode:
      s.data = kCspMode;
      break;
    case Value::InterpValue:
      s.data = iv;
      break;
    case Value::InterpExponent:
      s.data = static_cast<std::uint8_t>(ie);
      break;
    case Value::Window:
      s.data = cfg_.following_error_window;
      break;
    case Value::Heartbeat:
      s.data = cfg_.producer_heartbeat_ms;
      break;
  }
  n.sdo_request = s;
  n.sdo_pending = true;
  n.sdo_tries = 1;
  n.sdo_deadline_ns = now + cfg_.sdo_timeout_ns;
  send(encode_sdo_request(s));
  return false;
}

BusStatus CanopenMaster::step_bring_up() {
  if (mode_ != Mode::BringUp) return BusStatus::NotReady;
  const std::int64_t now = clock_.now_ns();
  drain(now);
  if (mode_ != Mode::BringUp) return BusStatus::ConfigError;  // an SDO abort or bad value
  if (transport_failed_) return fail(BusStatus::TransportError);
  if (now > deadline_ns_) {
    int stuck = -1;
    for (std::size_t i = 0; i < kAxes; ++i)
      if (nodes_[i].present && nodes_[i].state != Cia402State::OperationEnabled) stuck = int(i);
    const Node* n = stuck >= 0 ? &nodes_[std::size_t(stuck)] : nullptr;
    std::snprintf(failure_, sizeof failure_,
                  "bring-up timed out in phase %d; node %d last state %s%s", int(phase_),
                  n ? n->id : 0, n ? to_string(n->state) : "-",
                  n && !n->tpdo_seen && phase_ == Phase::Enable ? " (no TPDO received)" : "");
    return fail(BusStatus::Timeout);
  }

  if (phase_ == Phase::Boot) {
    bool all = true;
    for (const Node& n : nodes_) all = all && (!n.present || n.booted);
    // A drive that does not announce boot-up may still be there; SDO 0x1000 decides.
    if (!all && now - phase_start_ns_ < cfg_.boot_wait_ns) return BusStatus::NotReady;
    phase_ = Phase::Configure;
    for (Node& n : nodes_)
      if (n.present) sdo_next(n, now);
  }

  if (phase_ == Phase::Configure) {
    bool all_done = true;
    for (std::size_t i = 0; i < kAxes; ++i) {
      Node& n = nodes_[i];
      if (!n.present) continue;
      if (n.sdo_pending && now > n.sdo_deadline_ns) {
        if (n.sdo_tries >= cfg_.sdo_attempts) {
          FaultEvent e{FaultKind::SdoTimeout,
                       std::uint8_t(i),
                       n.id,
                       0,
                       0,
                       (std::uint32_t{n.sdo_request.index} << 8) | n.sdo_request.subindex,
                       now};
          push_fault(e);
          std::snprintf(failure_, sizeof failure_,
                        "node %u: no answer to SDO 0x%04X:%02X after %u attempts", n.id,
                        n.sdo_request.index, n.sdo_request.subindex, n.sdo_tries);
          return fail(BusStatus::Timeout);
        }
        ++n.sdo_tries;
        n.sdo_deadline_ns = now + cfg_.sdo_timeout_ns;
        send(encode_sdo_request(n.sdo_request));
      }
      if (n.sdo_pending || n.sdo_step < kScriptLength) all_done = false;
    }
    if (!all_done) return BusStatus::NotReady;
    for (const Node& n : nodes_)
      if (n.present) send(encode_nmt(NmtCommand::Start, n.id));
    phase_ = Phase::Enable;
    next_sync_ns_ = now;
  }

  if (phase_ == Phase::Enable) {
    check_heartbeats(now);
    for (std::size_t i = 0; i < kAxes; ++i) {
      if (nodes_[i].present && nodes_[i].lost) {
        std::snprintf(failure_, sizeof failure_, "node %u: heartbeat lost during bring-up",
                      nodes_[i].id);
        return fail(BusStatus::Fault);
      }
    }
    if (now < next_sync_ns_) return BusStatus::NotReady;
    next_sync_ns_ += cfg_.cycle_ns;
    if (next_sync_ns_ <= now) next_sync_ns_ = now + cfg_.cycle_ns;  // do not burst to catch up
    bool all_enabled = true;
    for (Node& n : nodes_) {
      if (!n.present) continue;
      if (!n.tpdo_seen) {
        n.cw = controlword::kDisableVoltage;
        all_enabled = false;
        continue;
      }
      const bool enabled = n.state == Cia402State::OperationEnabled;
      // Hold the drive where it is until it is enabled; once enabled keep that hold target.
      if (!enabled) n.target = n.actual;
      n.cw = controlword_toward_enabled(n.state, n.cw);
      all_enabled = all_enabled && enabled && n.hb_seen;
    }
    if (all_enabled) {
      phase_ = Phase::Done;
      mode_ = Mode::Running;
      for (Node& n : nodes_) n.fault = n.emcy_active = false;  // resets during bring-up
      fill_feedback();
      return BusStatus::Ok;
    }
    send_process_data(nullptr);
  }
  return transport_failed_ ? fail(BusStatus::TransportError) : BusStatus::NotReady;
}

void CanopenMaster::drain(std::int64_t now) {
  for (Node& n : nodes_) n.fresh = false;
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
  Node& n = nodes_[std::size_t(axis)];
  switch (c.function) {
    case CobFunction::Tpdo1:
      handle_tpdo(n, f);
      break;
    case CobFunction::Emcy:
      handle_emcy(n, std::size_t(axis), f, now);
      break;
    case CobFunction::Heartbeat:
      handle_heartbeat(n, f, now);
      break;
    case CobFunction::SdoTx:
      handle_sdo(n, std::size_t(axis), f, now);
      break;
    default:
      ++counters_.rx_ignored;
      break;
  }
}

void CanopenMaster::handle_tpdo(Node& n, const Frame& f) {
  Tpdo1 p{};
  if (decode_tpdo1(f, p) != DecodeStatus::Ok) {
    ++counters_.rx_ignored;
    return;
  }
  n.tpdo_seen = true;
  n.fresh = true;
  n.statusword = p.statusword;
  n.actual = p.actual_position;
  n.state = decode_statusword(p.statusword);
}

void CanopenMaster::handle_emcy(Node& n, std::size_t axis, const Frame& f, std::int64_t now) {
  Emcy e{};
  if (decode_emcy(f, e) != DecodeStatus::Ok) {
    ++counters_.rx_ignored;
    return;
  }
  ++counters_.emcy_received;
  if (e.error_code == emcy_code::kErrorReset) {
    n.emcy_active = false;
    return;
  }
  n.emcy_active = true;
  n.fault = true;
  push_fault({FaultKind::Emcy, std::uint8_t(axis), n.id, e.error_code, e.error_register, 0, now});
}

void CanopenMaster::handle_heartbeat(Node& n, const Frame& f, std::int64_t now) {
  Heartbeat h{};
  if (decode_heartbeat(f, h) != DecodeStatus::Ok) {
    ++counters_.rx_ignored;
    return;
  }
  if (h.state == NmtState::BootUp) n.booted = true;
  n.nmt = h.state;
  // After bring-up a drive that is not Operational ignores its RPDOs: it was reset or stopped.
  const bool cycling = mode_ == Mode::Running || mode_ == Mode::QuickStop;
  if (cycling && h.state != NmtState::Operational && !n.fault) {
    n.fault = true;
    const int axis = axis_of_node_[n.id];
    push_fault({FaultKind::NmtState, std::uint8_t(axis), n.id, 0, 0,
                static_cast<std::uint32_t>(h.state), now});
  }
  if (n.hb_armed && !n.lost) {
    n.hb_seen = true;
    n.last_hb_ns = now;
  }
}

void CanopenMaster::handle_sdo(Node& n, std::size_t axis, const Frame& f, std::int64_t now) {
  Sdo s{};
  if (decode_sdo_response(f, s) != DecodeStatus::Ok || !n.sdo_pending || mode_ != Mode::BringUp) {
    ++counters_.rx_ignored;
    return;
  }
  const Sdo& q = n.sdo_request;
  if (s.index != q.index || s.subindex != q.subindex) {
    ++counters_.rx_ignored;  // a stale answer to an earlier attempt
    return;
  }
  const SdoStep& st = kScript[n.sdo_step];
  if (s.kind == SdoKind::Abort) {
    push_fault({FaultKind::SdoAbort, std::uint8_t(axis), n.id, 0, 0, s.data, now});
    std::snprintf(failure_, sizeof failure_, "node %u: SDO 0x%04X:%02X aborted, code 0x%08X", n.id,
                  q.index, q.subindex, s.data);
    fail(BusStatus::ConfigError);
    return;
  }
  const bool upload = q.kind == SdoKind::UploadRequest;
  if ((upload && s.kind != SdoKind::UploadResponse) ||
      (!upload && s.kind != SdoKind::DownloadResponse)) {
    ++counters_.rx_ignored;
    return;
  }
  if (upload && (s.data & st.expect_mask) != st.expect) {
    std::snprintf(failure_, sizeof failure_,
                  "node %u: 0x%04X:%02X reads 0x%X, expected 0x%X (mask 0x%X)", n.id, q.index,
                  q.subindex, s.data, st.expect, st.expect_mask);
    fail(BusStatus::ConfigError);
    return;
  }
  if (q.index == 0x1017) {
    // Producer heartbeat configured: from now on its absence is a loss.
    n.hb_armed = true;
    n.last_hb_ns = now;
  }
  n.sdo_pending = false;
  ++n.sdo_step;
  sdo_next(n, now);
}

void CanopenMaster::check_heartbeats(std::int64_t now) {
  const std::int64_t limit = std::int64_t{cfg_.consumer_heartbeat_ms} * 1'000'000;
  for (std::size_t i = 0; i < kAxes; ++i) {
    Node& n = nodes_[i];
    if (!n.present || !n.hb_armed || n.lost) continue;
    if (now - n.last_hb_ns > limit) {
      n.lost = true;
      n.fault = true;
      ++counters_.heartbeat_losses;
      push_fault({FaultKind::HeartbeatLost, std::uint8_t(i), n.id, 0, 0,
                  static_cast<std::uint32_t>((now - n.last_hb_ns) / 1000), now});
    }
  }
}

void CanopenMaster::check_drive_faults(std::int64_t now) {
  for (std::size_t i = 0; i < kAxes; ++i) {
    Node& n = nodes_[i];
    if (!n.present || n.fault || !n.fresh || !is_fault_state(n.state)) continue;
    // The statusword says Fault but no EMCY told us (lost, or the drive does not send one).
    n.fault = true;
    push_fault({FaultKind::DriveFault, std::uint8_t(i), n.id, 0, 0, n.statusword, now});
  }
}

bool CanopenMaster::any_fault() const {
  for (const Node& n : nodes_)
    if (n.present && (n.fault || n.lost)) return true;
  return false;
}

void CanopenMaster::send_process_data(const JointVector* targets) {
  for (std::size_t i = 0; i < kAxes; ++i) {
    Node& n = nodes_[i];
    if (!n.present) continue;
    if (mode_ == Mode::Running) {
      n.cw = controlword::kEnableOperation;
      if (targets != nullptr) {
        const CountResult c = joint_to_counts(cfg_.joints[i], (*targets)[i]);
        // An unrepresentable target (NaN, overflow) is not sent: the drive keeps the last.
        if (c.in_range) n.target = c.counts;
      }
    } else if (mode_ == Mode::QuickStop) {
      n.cw = controlword::kQuickStop;
      n.target = n.actual;
    } else if (mode_ == Mode::Disabled) {
      n.cw = controlword::kShutdown;
      n.target = n.actual;
    }
    send(encode_rpdo1({n.id, n.cw, n.target}));
  }
  send(encode_sync());
}

void CanopenMaster::fill_feedback() {
  feedback_.any_fault = false;
  for (std::size_t i = 0; i < kAxes; ++i) {
    const Node& n = nodes_[i];
    AxisFeedback& a = feedback_.axes[i];
    if (!n.present) {
      a = AxisFeedback{};
      continue;
    }
    a.position_counts = n.actual;
    a.position_rad = counts_to_joint(cfg_.joints[i], n.actual);
    a.target_counts = n.target;
    a.statusword = n.statusword;
    a.state = n.state;
    a.fault = n.fault || n.lost || is_fault_state(n.state);
    a.lost = n.lost;
    a.fresh = n.fresh;
    feedback_.any_fault = feedback_.any_fault || a.fault;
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
    for (const Node& n : nodes_)
      if (n.present && !n.fresh) ++counters_.tpdo_missing;
  if (mode_ == Mode::Running && cfg_.quick_stop_on_fault && any_fault()) mode_ = Mode::QuickStop;
  send_process_data(&targets_rad);
  ++counters_.cycles;
  fill_feedback();
  out = feedback_;
  if (transport_failed_) return BusStatus::TransportError;
  return any_fault() ? BusStatus::Fault : BusStatus::Ok;
}

BusStatus CanopenMaster::quick_stop() {
  if (mode_ == Mode::Idle || mode_ == Mode::BringUp) return BusStatus::NotReady;
  mode_ = Mode::QuickStop;
  send_process_data(nullptr);
  return transport_failed_ ? BusStatus::TransportError : BusStatus::Ok;
}

BusStatus CanopenMaster::disable() {
  if (mode_ == Mode::Idle) return BusStatus::NotReady;
  mode_ = Mode::Disabled;
  send_process_data(nullptr);
  return transport_failed_ ? BusStatus::TransportError : BusStatus::Ok;
}

}  // namespace arcsym::hal::canopen
