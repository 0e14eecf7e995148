#include "puma_drives/drive_node.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "arcsym/hal/canopen/pdo.hpp"

namespace puma_drives {

namespace co = arcsym::hal::canopen;
namespace ab = co::sdo_abort;
using co::Cia402Command;
using co::DecodeStatus;

namespace {

constexpr std::int8_t kModeCsp = 8;

bool is_rpdo_comm(std::uint16_t i) {
  return i == 0x1400;
}
bool is_tpdo_comm(std::uint16_t i) {
  return i == 0x1800;
}
bool is_rpdo_map(std::uint16_t i) {
  return i == 0x1600;
}
bool is_tpdo_map(std::uint16_t i) {
  return i == 0x1A00;
}

// Transmission types this drive implements: synchronous 0..240, event-driven 254/255 (the
// remote-request types 252/253 are not supported, 241..251 are reserved).
bool transmission_type_ok(std::uint32_t t) {
  return t <= 240 || t == 254 || t == 255;
}

}  // namespace

ObjectDictionary make_drive_dictionary(std::uint8_t id, const AxisLimits& limits,
                                       const DriveSetup& setup) {
  using DT = DataType;
  using AC = Access;
  ObjectDictionary od;
  OdBuilder b{od};
  auto entry = [&b](auto&&... a) -> OdEntry& { return b.entry(a...); };
  auto var = [&b](auto&&... a) -> OdEntry& { return b.var(a...); };
  auto limit = &OdBuilder::limit;
  auto highest = [&](std::uint16_t index, ObjectCode code, const char* name, std::uint8_t n) {
    od.add_object(index, code, name);
    entry(index, 0, "Highest sub-index supported", DT::Unsigned8, AC::ReadOnly, n);
  };
  auto mapping = [&](std::uint16_t index, const char* name, const co::PdoMapping& m) {
    od.add_object(index, ObjectCode::Record, name);
    limit(entry(index, 0, "Number of mapped application objects", DT::Unsigned8, AC::ReadWrite,
                m.count),
          0, co::PdoMapping::kMaxEntries);
    static const char* const kNames[] = {"Application object 1", "Application object 2",
                                         "Application object 3", "Application object 4",
                                         "Application object 5", "Application object 6",
                                         "Application object 7", "Application object 8"};
    for (std::uint8_t k = 0; k < co::PdoMapping::kMaxEntries; ++k)
      entry(index, static_cast<std::uint8_t>(k + 1), kNames[k], DT::Unsigned32, AC::ReadWrite,
            k < m.count ? co::pdo_map_value(m.entries[k]) : 0u);
  };

  var(0x1000, "Device type", DT::Unsigned32, AC::ReadOnly, kDeviceType);
  var(0x1001, "Error register", DT::Unsigned8, AC::ReadOnly, 0, true);
  var(0x1005, "COB-ID SYNC", DT::Unsigned32, AC::ReadWrite, co::kSyncCobId);
  var(0x1006, "Communication cycle period", DT::Unsigned32, AC::ReadWrite, 0);
  var(0x1008, "Manufacturer device name", DT::VisibleString, AC::Const, 0).text = kDeviceName;
  highest(0x1016, ObjectCode::Array, "Consumer heartbeat time", 1);
  entry(0x1016, 1, "Consumer heartbeat time 1", DT::Unsigned32, AC::ReadWrite, 0);
  var(0x1017, "Producer heartbeat time", DT::Unsigned16, AC::ReadWrite, 0);
  highest(0x1018, ObjectCode::Record, "Identity object", 4);
  entry(0x1018, 1, "Vendor-ID", DT::Unsigned32, AC::ReadOnly,
        setup.vendor_id != 0 ? setup.vendor_id : kVendorId);
  entry(0x1018, 2, "Product code", DT::Unsigned32, AC::ReadOnly,
        setup.product_code != 0 ? setup.product_code : kProductCode);
  entry(0x1018, 3, "Revision number", DT::Unsigned32, AC::ReadOnly, kRevision);
  entry(0x1018, 4, "Serial number", DT::Unsigned32, AC::ReadOnly, id);
  highest(0x1400, ObjectCode::Record, "RPDO1 communication parameter", 2);
  entry(0x1400, 1, "COB-ID used by RPDO", DT::Unsigned32, AC::ReadWrite, co::rpdo1_cob_id(id));
  entry(0x1400, 2, "Transmission type", DT::Unsigned8, AC::ReadWrite, 0xFF);
  mapping(0x1600, "RPDO1 mapping parameter", setup.rpdo1);
  highest(0x1800, ObjectCode::Record, "TPDO1 communication parameter", 2);
  entry(0x1800, 1, "COB-ID used by TPDO", DT::Unsigned32, AC::ReadWrite, co::tpdo1_cob_id(id));
  entry(0x1800, 2, "Transmission type", DT::Unsigned8, AC::ReadWrite, 1);
  mapping(0x1A00, "TPDO1 mapping parameter", setup.tpdo1);
  var(0x603F, "Error code", DT::Unsigned16, AC::ReadOnly, 0, true);
  var(0x6040, "Controlword", DT::Unsigned16, AC::ReadWrite, 0, true);
  var(0x6041, "Statusword", DT::Unsigned16, AC::ReadOnly, 0, true);
  var(0x605A, "Quick stop option code", DT::Integer16, AC::ReadWrite,
      static_cast<std::uint16_t>(setup.quick_stop_option));
  var(0x6060, "Modes of operation", DT::Integer8, AC::ReadWrite, 0, true);
  var(0x6061, "Modes of operation display", DT::Integer8, AC::ReadOnly, 0, true);
  var(0x6064, "Position actual value", DT::Integer32, AC::ReadOnly, 0, true);
  limit(var(0x6065, "Following error window", DT::Unsigned32, AC::ReadWrite,
            setup.following_error_window != 0 ? setup.following_error_window
                                              : limits.following_error_window),
        1, 0xFFFFFFFF);
  var(0x607A, "Target position", DT::Integer32, AC::ReadWrite, 0, true);
  const bool own = setup.min_position_counts < setup.max_position_counts;
  highest(0x607D, ObjectCode::Array, "Software position limit", 2);
  entry(0x607D, 1, "Min position limit", DT::Integer32, AC::ReadWrite,
        static_cast<std::uint32_t>(own ? setup.min_position_counts : limits.min_position));
  entry(0x607D, 2, "Max position limit", DT::Integer32, AC::ReadWrite,
        static_cast<std::uint32_t>(own ? setup.max_position_counts : limits.max_position));
  limit(var(0x6084, "Profile deceleration", DT::Unsigned32, AC::ReadWrite,
            static_cast<std::uint32_t>(std::lround(limits.max_acceleration))),
        1, 0xFFFFFFFF);
  limit(var(0x6085, "Quick stop deceleration", DT::Unsigned32, AC::ReadWrite,
            static_cast<std::uint32_t>(std::lround(limits.quick_stop_deceleration))),
        1, 0xFFFFFFFF);
  highest(0x60C2, ObjectCode::Record, "Interpolation time period", 2);
  limit(entry(0x60C2, 1, "Interpolation time period value", DT::Unsigned8, AC::ReadWrite, 4), 1,
        255);
  limit(entry(0x60C2, 2, "Interpolation time index", DT::Integer8, AC::ReadWrite,
              static_cast<std::uint8_t>(-3)),
        -6, -3);
  var(0x6502, "Supported drive modes", DT::Unsigned32, AC::ReadOnly, 1u << 7);  // CSP only
  return od;
}

DriveNode::DriveNode(std::uint8_t id, const AxisLimits& limits, std::int32_t initial_position,
                     const DriveSetup& setup)
    : id_(id), limits_(limits), od_(make_drive_dictionary(id, limits, setup)) {
  pos_ = initial_position;
  actual_ = initial_position;
  target_ = initial_position;
  publish();
}

double DriveNode::period_s() const {
  return od_.get(0x60C2, 1) * std::pow(10.0, static_cast<double>(od_.get_signed(0x60C2, 2)));
}

std::int16_t DriveNode::quick_stop_option() const {
  return static_cast<std::int16_t>(od_.get_signed(0x605A, 0));
}

std::uint16_t DriveNode::statusword() const {
  namespace sw = co::statusword;
  std::uint16_t w = co::statusword_state_bits(state_) | sw::kRemote;
  if (state_ != Cia402State::NotReadyToSwitchOn && state_ != Cia402State::SwitchOnDisabled)
    w |= sw::kVoltageEnabled;
  if (state_ == Cia402State::OperationEnabled) {
    w |= sw::kFollowsTarget;
    if (actual_ == target_ && vel_ == 0.0) w |= sw::kTargetReached;
  }
  if (following_error_) w |= sw::kFollowingError;
  return w;
}

void DriveNode::publish() {
  od_.set(0x6041, 0, statusword());
  od_.set(0x6064, 0, static_cast<std::uint32_t>(actual_));
  od_.set(0x1001, 0, error_register_);
  od_.set(0x6061, 0, od_.get(0x6060, 0));
}

std::int64_t DriveNode::next_deadline_ns() const {
  std::int64_t t = hb_.next_deadline_ns(heartbeat_ms(), od_.get(0x1016, 1));
  if (state_ == Cia402State::FaultReactionActive) t = std::min(t, reaction_ns_ + 1'000'000);
  return t;
}

void DriveNode::enter(Cia402State s) {
  if (s == Cia402State::OperationEnabled && state_ != Cia402State::OperationEnabled) {
    // Enabling holds the present position: the first target is judged against it.
    target_ = actual_;
    pos_ = actual_;
    vel_ = 0.0;
    od_.set(0x607A, 0, static_cast<std::uint32_t>(actual_));
  }
  state_ = s;
}

void DriveNode::power_on(std::int64_t now_ns, std::vector<Frame>& out) {
  reset_application();
  reset_communication(now_ns, out);
}

void DriveNode::reset_application() {
  state_ = Cia402State::SwitchOnDisabled;  // NotReadyToSwitchOn self-test passes at once
  controlword_ = 0;
  od_.reset(0x2000, 0xFFFF);
  error_register_ = 0;
  following_error_ = false;
  reaction_ramp_ = false;
  rpdo_pending_ = rpdo_fresh_ = false;
  vel_ = 0.0;
  pos_ = actual_;  // the absolute encoder keeps the position across a reset
  target_ = actual_;
  od_.set(0x607A, 0, static_cast<std::uint32_t>(actual_));
  publish();
}

void DriveNode::reset_communication(std::int64_t now, std::vector<Frame>& out) {
  od_.reset(0x1000, 0x1FFF);
  rpdo_pending_ = rpdo_fresh_ = false;
  sdo_.reset();
  hb_.reset(now);
  tpdo_syncs_ = 0;
  tpdo_sent_ = false;
  publish();
  out.push_back(co::encode_heartbeat(id_, NmtState::BootUp));
  nmt_ = NmtState::PreOperational;
}

void DriveNode::raise_fault(std::uint16_t code, std::int64_t now_ns, std::vector<Frame>& out,
                            bool ramp) {
  if (state_ == Cia402State::Fault || state_ == Cia402State::FaultReactionActive) return;
  const Cia402State before = state_;
  const bool moving =
      before == Cia402State::OperationEnabled || before == Cia402State::QuickStopActive;
  state_ = Cia402State::FaultReactionActive;
  // Fault reaction: a supervision fault brakes at once; a lost master ramps down on the
  // quick-stop deceleration (nobody commands the drive any more, it stops on its own).
  reaction_ramp_ = ramp && moving && vel_ != 0.0;
  reaction_ns_ = now_ns;
  if (!reaction_ramp_) vel_ = 0.0;
  error_register_ = error_register_for(code);
  last_emcy_ = code;
  od_.set(0x603F, 0, code);
  following_error_ = code == co::emcy_code::kFollowingError;
  publish();
  co::Emcy e{};
  e.node = id_;
  e.error_code = code;
  e.error_register = error_register_;
  e.vendor[0] = static_cast<std::uint8_t>(before);
  co::put_u32(&e.vendor[1], static_cast<std::uint32_t>(actual_));
  // EMCY is sent in Pre-operational and Operational, not in Stopped (CiA 301 7.2.7.3).
  if (nmt_ != NmtState::Stopped) {
    out.push_back(co::encode_emcy(e));
    ++counters_.emcys;
  }
}

bool DriveNode::ramp_down(double dt, double deceleration) {
  const double dv = deceleration * dt;
  if (vel_ > 0.0) {
    const double v = std::max(0.0, vel_ - dv);
    pos_ += 0.5 * (vel_ + v) * dt;
    vel_ = v;
  } else if (vel_ < 0.0) {
    const double v = std::min(0.0, vel_ + dv);
    pos_ += 0.5 * (vel_ + v) * dt;
    vel_ = v;
  }
  actual_ = static_cast<std::int32_t>(std::nearbyint(pos_));
  return vel_ == 0.0;
}

void DriveNode::on_tick(std::int64_t now, std::vector<Frame>& out) {
  if (state_ == Cia402State::FaultReactionActive) {
    if (reaction_ramp_) {
      const double dt = static_cast<double>(now - reaction_ns_) * 1e-9;
      reaction_ns_ = now;
      if (dt > 0.0 && ramp_down(dt, static_cast<double>(od_.get(0x6085, 0)))) {
        reaction_ramp_ = false;
        state_ = Cia402State::Fault;
      }
    } else {
      state_ = Cia402State::Fault;
    }
    publish();
  }
  // Heartbeat producer, and the consumer: the watched producer (the master) fell silent.
  if (hb_.on_tick(id_, nmt_, heartbeat_ms(), od_.get(0x1016, 1), now, out, counters_))
    raise_fault(co::emcy_code::kHeartbeatError, now, out, true);
}

void DriveNode::on_frame(const Frame& f, std::int64_t now, std::vector<Frame>& out) {
  if (!co::is_standard_data_frame(f)) return;  // extended, remote, error frames: not ours
  const std::uint32_t id = f.can_id & CAN_SFF_MASK;
  if (id == co::kNmtCobId) return handle_nmt(f, now, out);
  if (id == (od_.get(0x1005, 0) & CAN_SFF_MASK)) {
    if (nmt_ != NmtState::Operational) return;
    // SYNC on whatever identifier 0x1005 names: no data, or a counter 1..240 (CiA 301 7.2.5).
    if (f.len == 0 || (f.len == 1 && f.data[0] >= 1 && f.data[0] <= 240))
      handle_sync(now, out);
    else
      ++counters_.malformed;
    return;
  }
  if (id == co::sdo_rx_cob_id(id_)) {
    if (nmt_ != NmtState::Stopped) sdo_.on_request(f, id_, od_, *this, now, out, counters_);
    return;
  }
  const std::uint32_t rpdo = od_.get(0x1400, 1);
  if ((rpdo & kPdoInvalid) == 0 && id == (rpdo & CAN_SFF_MASK)) {
    if (nmt_ == NmtState::Operational) handle_rpdo(f, now, out);
    return;
  }
  if ((id & 0x780) == co::kHeartbeatBase) hb_.on_frame(f, id_, od_.get(0x1016, 1), now, counters_);
}

void DriveNode::handle_nmt(const Frame& f, std::int64_t now, std::vector<Frame>& out) {
  co::NmtCommand c{};
  if (!nmt_command_for(f, id_, c, counters_)) return;
  switch (c) {
    case co::NmtCommand::Start:
      nmt_ = NmtState::Operational;
      break;
    case co::NmtCommand::Stop:
      nmt_ = NmtState::Stopped;
      break;
    case co::NmtCommand::EnterPreOperational:
      nmt_ = NmtState::PreOperational;
      break;
    case co::NmtCommand::ResetNode:
      reset_application();
      reset_communication(now, out);
      break;
    case co::NmtCommand::ResetCommunication:
      reset_communication(now, out);
      break;
  }
}

bool DriveNode::decode_rpdo(const Frame& f) {
  co::PdoMapping m;
  m.count = static_cast<std::uint8_t>(od_.get(0x1600, 0));
  for (std::uint8_t k = 0; k < m.count && k < co::PdoMapping::kMaxEntries; ++k)
    m.entries[k] = co::pdo_map_entry(od_.get(0x1600, static_cast<std::uint8_t>(k + 1)));
  co::PdoLayout l;
  std::array<std::uint32_t, co::PdoMapping::kMaxEntries> v{};
  // The mapping was checked when it was written; a frame of another length is not processed
  // (CiA 301 7.2.2.2: a PDO shorter than its mapping is an error, longer ones are refused too).
  if (co::pdo_layout(m, l) != co::PdoLayoutStatus::Ok ||
      co::pdo_unpack(f, f.can_id & CAN_SFF_MASK, l, v) != DecodeStatus::Ok)
    return false;
  for (std::uint8_t k = 0; k < l.count; ++k)
    od_.set(l.entries[k].index, l.entries[k].subindex, v[k]);
  return true;
}

void DriveNode::handle_rpdo(const Frame& f, std::int64_t now, std::vector<Frame>& out) {
  const std::uint32_t type = od_.get(0x1400, 2);
  if (type <= 240) {
    // Synchronous: the data takes effect at the next SYNC (checked then against the mapping).
    rpdo_frame_ = f;
    rpdo_pending_ = true;
    ++counters_.rpdos;
    return;
  }
  if (!decode_rpdo(f)) {
    ++counters_.malformed;
    return;
  }
  ++counters_.rpdos;
  rpdo_fresh_ = true;
  apply_command(static_cast<std::uint16_t>(od_.get(0x6040, 0)), now, out);
}

void DriveNode::apply_command(std::uint16_t cw, std::int64_t now, std::vector<Frame>& out) {
  const Cia402Command cmd = co::decode_controlword(cw, controlword_);
  controlword_ = cw;
  Cia402State next = co::next_state(state_, cmd);
  if (next == state_) return;
  // Only CSP is implemented: refuse to enable in any other mode, as a drive would.
  if (next == Cia402State::OperationEnabled && mode() != kModeCsp) return;
  const std::int16_t qs = quick_stop_option();
  // Transition 16 (back to Operation Enabled) exists only for the options that stay in
  // Quick Stop Active (5..8).
  if (state_ == Cia402State::QuickStopActive && next == Cia402State::OperationEnabled && qs < 5)
    return;
  // Option 0: the quick stop disables the drive function at once.
  if (next == Cia402State::QuickStopActive && qs == 0) {
    vel_ = 0.0;
    next = Cia402State::SwitchOnDisabled;
  }
  if (state_ == Cia402State::Fault && next == Cia402State::SwitchOnDisabled) {
    error_register_ = 0;
    following_error_ = false;
    od_.set(0x603F, 0, 0);
    co::Emcy e{};
    e.node = id_;  // error code 0x0000: error reset
    if (nmt_ != NmtState::Stopped) out.push_back(co::encode_emcy(e));
  }
  (void)now;
  enter(next);
  publish();
}

void DriveNode::handle_sync(std::int64_t now, std::vector<Frame>& out) {
  ++counters_.syncs;
  if (state_ == Cia402State::FaultReactionActive && !reaction_ramp_) state_ = Cia402State::Fault;
  bool fresh = rpdo_fresh_;
  rpdo_fresh_ = false;
  if (rpdo_pending_) {
    rpdo_pending_ = false;
    if (decode_rpdo(rpdo_frame_)) {
      fresh = true;
      apply_command(static_cast<std::uint16_t>(od_.get(0x6040, 0)), now, out);
    } else {
      ++counters_.malformed;
    }
  }
  if (state_ == Cia402State::OperationEnabled) {
    const std::int32_t t = fresh ? static_cast<std::int32_t>(od_.get(0x607A, 0)) : target_;
    const double dt = period_s();
    const double max_step = limits_.max_step_periods * limits_.max_velocity * dt + 2.0;
    const auto lo = static_cast<std::int32_t>(od_.get_signed(0x607D, 1));
    const auto hi = static_cast<std::int32_t>(od_.get_signed(0x607D, 2));
    if (std::fabs(static_cast<double>(t) - static_cast<double>(target_)) > max_step) {
      raise_fault(co::emcy_code::kTargetJump, now, out);
    } else if (t < lo || t > hi) {
      raise_fault(co::emcy_code::kReferenceLimit, now, out);
    } else {
      target_ = t;
    }
  }
  move(now, out);
  publish();
  send_tpdo(out);
}

void DriveNode::send_tpdo(std::vector<Frame>& out) {
  const std::uint32_t cob = od_.get(0x1800, 1);
  if (cob & kPdoInvalid) return;
  co::PdoMapping m;
  m.count = static_cast<std::uint8_t>(od_.get(0x1A00, 0));
  for (std::uint8_t k = 0; k < m.count && k < co::PdoMapping::kMaxEntries; ++k)
    m.entries[k] = co::pdo_map_entry(od_.get(0x1A00, static_cast<std::uint8_t>(k + 1)));
  co::PdoLayout l;
  if (co::pdo_layout(m, l) != co::PdoLayoutStatus::Ok) return;
  std::array<std::uint32_t, co::PdoMapping::kMaxEntries> v{};
  for (std::uint8_t k = 0; k < l.count; ++k)
    v[k] = od_.get(l.entries[k].index, l.entries[k].subindex);
  const Frame f = co::pdo_pack(cob & CAN_SFF_MASK, l, v);
  const std::uint32_t type = od_.get(0x1800, 2);
  if (type >= 1 && type <= 240) {
    // Cyclic synchronous: every type-th SYNC.
    if (++tpdo_syncs_ < type) return;
    tpdo_syncs_ = 0;
  } else {
    // Acyclic (0) and event-driven (254/255): when the data changed. The data only changes on
    // SYNC here (motion is computed there), so SYNC is when the change is seen.
    if (tpdo_sent_ && tpdo_last_.len == f.len && std::memcmp(tpdo_last_.data, f.data, f.len) == 0)
      return;
  }
  tpdo_last_ = f;
  tpdo_sent_ = true;
  ++counters_.tpdos;
  out.push_back(f);
}

void DriveNode::move(std::int64_t now, std::vector<Frame>& out) {
  const double dt = period_s();
  if (state_ == Cia402State::OperationEnabled) {
    const double v_want = (target_ - pos_) / dt;
    const double dv = limits_.max_acceleration * dt;
    double v = std::clamp(v_want, vel_ - dv, vel_ + dv);
    v = std::clamp(v, -limits_.max_velocity, limits_.max_velocity);
    // Within limits the drive lands exactly on the (integer) target; otherwise it lags.
    pos_ = (v == v_want) ? static_cast<double>(target_) : pos_ + v * dt;
    vel_ = v;
    actual_ = static_cast<std::int32_t>(std::nearbyint(pos_));  // encoder quantisation
    const double err = std::fabs(static_cast<double>(target_) - static_cast<double>(actual_));
    if (err > static_cast<double>(od_.get(0x6065, 0)))
      raise_fault(co::emcy_code::kFollowingError, now, out);
  } else if (state_ == Cia402State::QuickStopActive) {
    // 0x605A: 1 and 5 brake on the slow-down ramp (0x6084), 2 and 6 on the quick-stop ramp
    // (0x6085); 1 and 2 then switch the drive off, 5 and 6 hold it in Quick Stop Active.
    const std::int16_t qs = quick_stop_option();
    const double decel = static_cast<double>(od_.get(qs == 1 || qs == 5 ? 0x6084 : 0x6085, 0));
    if (ramp_down(dt, decel) && qs < 5) state_ = Cia402State::SwitchOnDisabled;
  } else if (state_ == Cia402State::FaultReactionActive && reaction_ramp_) {
    // The ramping fault reaction runs on time in on_tick (the master may be gone: no SYNC).
  } else {
    vel_ = 0.0;
    actual_ = static_cast<std::int32_t>(std::nearbyint(pos_));
  }
}

std::uint32_t DriveNode::check_pdo_comm(const OdEntry& e, std::uint32_t v) const {
  if (e.subindex == 2) return transmission_type_ok(v) ? 0 : ab::kValueRange;
  return check_pdo_cob_id(e.value, v);
}

std::uint32_t DriveNode::check_pdo_map(const OdEntry& e, std::uint32_t v) const {
  const bool rx = is_rpdo_map(e.index);
  const std::uint16_t comm = rx ? 0x1400 : 0x1800;
  // The mapping of a PDO that exists cannot change (CiA 301 7.5.2.36: destroy it first), nor
  // an entry while sub-index 0 says the mapping is in use.
  if ((od_.get(comm, 1) & kPdoInvalid) == 0) return ab::kDeviceState;
  auto mappable = [&](std::uint32_t m) -> std::uint32_t {
    const co::PdoMapEntry me = co::pdo_map_entry(m);
    const OdEntry* o = od_.find(me.index, me.subindex);
    if (o == nullptr || !o->pdo_mappable || type_size(o->type) * 8u != me.bits)
      return ab::kNotMappable;
    if (rx ? !writable(o->access) : !readable(o->access)) return ab::kNotMappable;
    return 0;
  };
  if (e.subindex != 0) {
    if (od_.get(e.index, 0) != 0) return ab::kDeviceState;
    return v == 0 ? 0 : mappable(v);
  }
  unsigned bits = 0;
  for (std::uint8_t k = 1; k <= v; ++k) {
    const std::uint32_t m = od_.get(e.index, k);
    if (const std::uint32_t a = mappable(m)) return a;
    bits += m & 0xFF;
  }
  return bits > 64 ? ab::kPdoLength : 0;
}

std::uint32_t DriveNode::sdo_write(OdEntry& e, std::uint32_t v, std::int64_t n, std::int64_t now,
                                   std::vector<Frame>& out) {
  std::uint32_t a = 0;
  if (is_rpdo_comm(e.index) || is_tpdo_comm(e.index)) {
    if ((a = check_pdo_comm(e, v))) return a;
    if (is_tpdo_comm(e.index)) {  // a TPDO created anew starts its counting afresh
      tpdo_syncs_ = 0;
      tpdo_sent_ = false;
    }
  } else if (is_rpdo_map(e.index) || is_tpdo_map(e.index)) {
    if ((a = check_pdo_map(e, v))) return a;
  }
  switch (e.index) {
    case 0x1005:
      if ((a = check_sync_cob_id(v))) return a;
      break;
    case 0x1016:
      hb_.consumer_written();
      break;
    case 0x1017:
      hb_.producer_written(static_cast<std::uint16_t>(v), now);
      break;
    case 0x6040:
      e.value = v;
      apply_command(static_cast<std::uint16_t>(v), now, out);
      return 0;
    case 0x6060:
      if (n != 0 && n != kModeCsp) return ab::kValueRange;
      if (state_ == Cia402State::OperationEnabled && n != mode()) return ab::kDeviceState;
      e.value = v;
      publish();
      return 0;
    case 0x605A:
      if (n != 0 && n != 1 && n != 2 && n != 5 && n != 6) return ab::kValueRange;
      break;
    case 0x607A:
      // Target by SDO would bypass the per-SYNC jump check; CSP takes targets by PDO only.
      return ab::kDeviceState;
    case 0x60C2:
      if (state_ == Cia402State::OperationEnabled) return ab::kDeviceState;
      break;
    default:
      break;
  }
  e.value = v;
  return 0;
}

}  // namespace puma_drives
