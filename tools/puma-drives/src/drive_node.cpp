#include "puma_drives/drive_node.hpp"

#include <algorithm>
#include <cmath>

namespace puma_drives {

namespace co = arcsym::hal::canopen;
using co::Cia402Command;
using co::DecodeStatus;

namespace {

constexpr std::uint32_t kDeviceType = 0x00020192;   // CiA 402, servo drive
constexpr std::uint32_t kVendorId = 0x00000A5C;     // not a registered vendor: an emulator
constexpr std::uint32_t kProductCode = 0x00000560;  // Puma 560 joint drive
constexpr std::uint32_t kRevision = 0x00010000;
constexpr std::int8_t kModeCsp = 8;

std::uint8_t error_register_for(std::uint16_t code) {
  std::uint8_t r = co::error_register::kGeneric;
  switch (code >> 12) {
    case 0x2:
      r |= co::error_register::kCurrent;
      break;
    case 0x3:
      r |= co::error_register::kVoltage;
      break;
    case 0x4:
      r |= co::error_register::kTemperature;
      break;
    case 0x8:
      r |= ((code >> 8) == 0x81) ? co::error_register::kCommunication
                                 : co::error_register::kDeviceProfile;
      break;
    case 0xF:
      r |= co::error_register::kManufacturer;
      break;
    default:
      break;
  }
  return r;
}

// Value as the object's declared type, for the SDO "length" check and sign handling.
bool size_ok(std::uint8_t given, std::uint8_t object_size) {
  return given == 0 || given == object_size;
}

}  // namespace

DriveNode::DriveNode(std::uint8_t id, const AxisLimits& limits, std::int32_t initial_position)
    : id_(id), limits_(limits), defaults_(limits) {
  pos_ = initial_position;
  actual_ = initial_position;
  target_ = initial_position;
}

double DriveNode::period_s() const {
  return interp_value_ * std::pow(10.0, static_cast<double>(interp_exponent_));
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

std::int64_t DriveNode::next_deadline_ns() const {
  return heartbeat_ms_ > 0 ? next_heartbeat_ns_ : INT64_MAX;
}

void DriveNode::enter(Cia402State s) {
  if (s == Cia402State::OperationEnabled && state_ != Cia402State::OperationEnabled) {
    // Enabling holds the present position: the first target is judged against it.
    target_ = actual_;
    pos_ = actual_;
    vel_ = 0.0;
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
  mode_ = 0;
  interp_value_ = 4;
  interp_exponent_ = -3;
  limits_ = defaults_;
  error_register_ = 0;
  following_error_ = false;
  rpdo_pending_ = false;
  vel_ = 0.0;
  pos_ = actual_;  // the absolute encoder keeps the position across a reset
  target_ = actual_;
}

void DriveNode::reset_communication(std::int64_t now, std::vector<Frame>& out) {
  heartbeat_ms_ = 0;
  rpdo_pending_ = false;
  out.push_back(co::encode_heartbeat(id_, NmtState::BootUp));
  nmt_ = NmtState::PreOperational;
  next_heartbeat_ns_ = now;
}

void DriveNode::raise_fault(std::uint16_t code, std::int64_t now_ns, std::vector<Frame>& out) {
  (void)now_ns;
  if (state_ == Cia402State::Fault || state_ == Cia402State::FaultReactionActive) return;
  const Cia402State before = state_;
  state_ = Cia402State::FaultReactionActive;
  // Fault reaction: brake at once (option code 2 would ramp; a stop is the safe default).
  vel_ = 0.0;
  error_register_ = error_register_for(code);
  last_emcy_ = code;
  following_error_ = code == co::emcy_code::kFollowingError;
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

void DriveNode::on_tick(std::int64_t now, std::vector<Frame>& out) {
  if (state_ == Cia402State::FaultReactionActive) state_ = Cia402State::Fault;
  if (heartbeat_ms_ > 0 && now >= next_heartbeat_ns_) {
    out.push_back(co::encode_heartbeat(id_, nmt_));
    const std::int64_t period = std::int64_t{heartbeat_ms_} * 1'000'000;
    next_heartbeat_ns_ += period;
    if (next_heartbeat_ns_ <= now) next_heartbeat_ns_ = now + period;  // after a stall
  }
}

void DriveNode::on_frame(const Frame& f, std::int64_t now, std::vector<Frame>& out) {
  if (!co::is_standard_data_frame(f)) return;  // extended, remote, error frames: not ours
  const co::CobInfo c = co::classify_cob_id(f.can_id & CAN_SFF_MASK);
  switch (c.function) {
    case co::CobFunction::Nmt:
      handle_nmt(f, now, out);
      break;
    case co::CobFunction::Sync:
      if (nmt_ == NmtState::Operational) {
        co::SyncMessage s{};
        if (co::decode_sync(f, s) == DecodeStatus::Ok)
          handle_sync(now, out);
        else
          ++counters_.malformed;
      }
      break;
    case co::CobFunction::SdoRx:
      if (c.node == id_ && nmt_ != NmtState::Stopped) handle_sdo(f, now, out);
      break;
    case co::CobFunction::Rpdo1:
      if (c.node == id_ && nmt_ == NmtState::Operational) handle_rpdo(f);
      break;
    default:
      break;
  }
}

void DriveNode::handle_nmt(const Frame& f, std::int64_t now, std::vector<Frame>& out) {
  co::NmtMessage m{};
  if (co::decode_nmt(f, m) != DecodeStatus::Ok) {
    ++counters_.malformed;
    return;
  }
  if (m.node != 0 && m.node != id_) return;
  switch (m.command) {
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

void DriveNode::handle_rpdo(const Frame& f) {
  co::Rpdo1 p{};
  if (co::decode_rpdo1(f, p) != DecodeStatus::Ok) {
    ++counters_.malformed;
    return;
  }
  ++counters_.rpdos;
  rpdo_pending_ = true;
  rpdo_cw_ = p.controlword;
  rpdo_target_ = p.target_position;
}

void DriveNode::apply_command(std::uint16_t cw, std::int64_t now, std::vector<Frame>& out) {
  const Cia402Command cmd = co::decode_controlword(cw, controlword_);
  controlword_ = cw;
  const Cia402State next = co::next_state(state_, cmd);
  if (next == state_) return;
  // Only CSP is implemented: refuse to enable in any other mode, as a drive would.
  if (next == Cia402State::OperationEnabled && mode_ != kModeCsp) return;
  if (state_ == Cia402State::Fault && next == Cia402State::SwitchOnDisabled) {
    error_register_ = 0;
    following_error_ = false;
    co::Emcy e{};
    e.node = id_;  // error code 0x0000: error reset
    if (nmt_ != NmtState::Stopped) out.push_back(co::encode_emcy(e));
  }
  (void)now;
  enter(next);
}

void DriveNode::handle_sync(std::int64_t now, std::vector<Frame>& out) {
  ++counters_.syncs;
  if (state_ == Cia402State::FaultReactionActive) state_ = Cia402State::Fault;
  const bool fresh = rpdo_pending_;
  if (fresh) apply_command(rpdo_cw_, now, out);
  rpdo_pending_ = false;
  if (state_ == Cia402State::OperationEnabled) {
    const std::int32_t t = fresh ? rpdo_target_ : target_;
    const double dt = period_s();
    const double max_step = limits_.max_step_periods * limits_.max_velocity * dt + 2.0;
    if (std::fabs(static_cast<double>(t) - static_cast<double>(target_)) > max_step) {
      raise_fault(co::emcy_code::kTargetJump, now, out);
    } else if (t < limits_.min_position || t > limits_.max_position) {
      raise_fault(co::emcy_code::kReferenceLimit, now, out);
    } else {
      target_ = t;
    }
  }
  move(now, out);
  co::Tpdo1 p{id_, statusword(), actual_};
  out.push_back(co::encode_tpdo1(p));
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
  } else if (state_ == Cia402State::QuickStopActive && vel_ != 0.0) {
    const double dv = limits_.quick_stop_deceleration * dt;
    vel_ = vel_ > 0.0 ? std::max(0.0, vel_ - dv) : std::min(0.0, vel_ + dv);
    pos_ += vel_ * dt;
  } else {
    vel_ = 0.0;
  }
  actual_ = static_cast<std::int32_t>(std::nearbyint(pos_));  // encoder quantisation
  if (state_ == Cia402State::OperationEnabled) {
    const double err = std::fabs(static_cast<double>(target_) - static_cast<double>(actual_));
    if (err > limits_.following_error_window) raise_fault(co::emcy_code::kFollowingError, now, out);
  }
}

std::uint32_t DriveNode::sdo_read(std::uint16_t index, std::uint8_t sub, std::uint32_t& v,
                                  std::uint8_t& size) const {
  namespace ab = co::sdo_abort;
  auto one = [&](std::uint32_t value, std::uint8_t sz) {
    if (sub != 0) return ab::kNoSubindex;
    v = value;
    size = sz;
    return 0u;
  };
  switch (index) {
    case 0x1000:
      return one(kDeviceType, 4);
    case 0x1001:
      return one(error_register_, 1);
    case 0x1017:
      return one(heartbeat_ms_, 2);
    case 0x1018: {
      const std::uint32_t vals[] = {4, kVendorId, kProductCode, kRevision, id_};
      if (sub > 4) return ab::kNoSubindex;
      v = vals[sub];
      size = sub == 0 ? 1 : 4;
      return 0;
    }
    case 0x6040:
      return one(controlword_, 2);
    case 0x6041:
      return one(statusword(), 2);
    case 0x6060:
      return one(static_cast<std::uint8_t>(mode_), 1);
    case 0x6061:
      return one(static_cast<std::uint8_t>(mode_), 1);
    case 0x6064:
      return one(static_cast<std::uint32_t>(actual_), 4);
    case 0x6065:
      return one(limits_.following_error_window, 4);
    case 0x607A:
      return one(static_cast<std::uint32_t>(target_), 4);
    case 0x607D: {
      if (sub > 2) return ab::kNoSubindex;
      v = sub == 0
              ? 2u
              : static_cast<std::uint32_t>(sub == 1 ? limits_.min_position : limits_.max_position);
      size = sub == 0 ? 1 : 4;
      return 0;
    }
    case 0x60C2: {
      if (sub > 2) return ab::kNoSubindex;
      v = sub == 0 ? 2u : sub == 1 ? interp_value_ : static_cast<std::uint8_t>(interp_exponent_);
      size = 1;
      return 0;
    }
    case 0x6502:
      return one(1u << 7, 4);  // supported drive modes: CSP only
    default:
      return ab::kNoObject;
  }
}

std::uint32_t DriveNode::sdo_write(std::uint16_t index, std::uint8_t sub, std::uint32_t v,
                                   std::uint8_t size, std::int64_t now, std::vector<Frame>& out) {
  namespace ab = co::sdo_abort;
  auto check = [&](std::uint8_t max_sub, std::uint8_t object_size) -> std::uint32_t {
    if (sub > max_sub) return ab::kNoSubindex;
    if (!size_ok(size, object_size)) return ab::kLengthMismatch;
    return 0;
  };
  std::uint32_t a = 0;
  switch (index) {
    case 0x1000:
    case 0x1001:
    case 0x1018:
    case 0x6041:
    case 0x6061:
    case 0x6064:
    case 0x6502: {
      std::uint32_t dummy = 0;
      std::uint8_t sz = 0;
      const std::uint32_t r = sdo_read(index, sub, dummy, sz);
      return r != 0 ? r : ab::kReadOnly;
    }
    case 0x1017:
      if ((a = check(0, 2))) return a;
      heartbeat_ms_ = static_cast<std::uint16_t>(v);
      next_heartbeat_ns_ = now + std::int64_t{heartbeat_ms_} * 1'000'000;
      return 0;
    case 0x6040:
      if ((a = check(0, 2))) return a;
      apply_command(static_cast<std::uint16_t>(v), now, out);
      return 0;
    case 0x6060: {
      if ((a = check(0, 1))) return a;
      const auto m = static_cast<std::int8_t>(v & 0xFF);
      if (m != 0 && m != kModeCsp) return ab::kValueRange;
      if (state_ == Cia402State::OperationEnabled && m != mode_) return ab::kDeviceState;
      mode_ = m;
      return 0;
    }
    case 0x6065:
      if ((a = check(0, 4))) return a;
      if (v == 0) return ab::kValueRange;
      limits_.following_error_window = v;
      return 0;
    case 0x607A:
      // Target by SDO would bypass the per-SYNC jump check; CSP takes targets by PDO only.
      if ((a = check(0, 4))) return a;
      return ab::kDeviceState;
    case 0x607D: {
      if (sub == 0) return ab::kReadOnly;
      if ((a = check(2, 4))) return a;
      const auto p = static_cast<std::int32_t>(v);
      if (sub == 1)
        limits_.min_position = p;
      else
        limits_.max_position = p;
      return 0;
    }
    case 0x60C2: {
      if (sub == 0) return ab::kReadOnly;
      if ((a = check(2, 1))) return a;
      if (state_ == Cia402State::OperationEnabled) return ab::kDeviceState;
      if (sub == 1) {
        if (v == 0) return ab::kValueRange;
        interp_value_ = static_cast<std::uint8_t>(v);
      } else {
        const auto e = static_cast<std::int8_t>(v & 0xFF);
        if (e < -6 || e > -3) return ab::kValueRange;
        interp_exponent_ = e;
      }
      return 0;
    }
    default:
      return ab::kNoObject;
  }
}

void DriveNode::handle_sdo(const Frame& f, std::int64_t now, std::vector<Frame>& out) {
  co::Sdo q{};
  const DecodeStatus d = co::decode_sdo_request(f, q);
  if (d == DecodeStatus::WrongLength || d == DecodeStatus::NotData || d == DecodeStatus::WrongId) {
    ++counters_.malformed;  // CiA 301: SDO frames are always 8 bytes; anything else is noise
    return;
  }
  ++counters_.sdo_requests;
  co::Sdo r{};
  r.node = id_;
  r.index = q.index;
  r.subindex = q.subindex;
  auto abort = [&](std::uint32_t code) {
    r.kind = co::SdoKind::Abort;
    r.data = code;
    ++counters_.sdo_aborts;
    out.push_back(co::encode_sdo_response(r));
  };
  if (d != DecodeStatus::Ok) return abort(co::sdo_abort::kBadCommand);  // segmented/block
  switch (q.kind) {
    case co::SdoKind::Abort:
      return;  // the client gave up; nothing outstanding here
    case co::SdoKind::UploadRequest: {
      std::uint32_t v = 0;
      std::uint8_t size = 0;
      if (const std::uint32_t a = sdo_read(q.index, q.subindex, v, size)) return abort(a);
      r.kind = co::SdoKind::UploadResponse;
      r.data = v;
      r.size = size;
      out.push_back(co::encode_sdo_response(r));
      return;
    }
    case co::SdoKind::DownloadRequest: {
      if (const std::uint32_t a = sdo_write(q.index, q.subindex, q.data, q.size, now, out))
        return abort(a);
      r.kind = co::SdoKind::DownloadResponse;
      out.push_back(co::encode_sdo_response(r));
      return;
    }
    default:
      return abort(co::sdo_abort::kBadCommand);
  }
}

}  // namespace puma_drives
