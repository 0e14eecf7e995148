#include "puma_drives/power_source_node.hpp"

#include <algorithm>

#include "arcsym/hal/canopen/cob_id.hpp"

namespace puma_drives {

namespace co = arcsym::hal::canopen;
namespace ab = co::sdo_abort;
using co::DecodeStatus;

namespace {

constexpr std::uint8_t kOutputBits =
    co::arc_out::kGas | co::arc_out::kArcOn | co::arc_out::kWireInch;

// The fixed process-data mapping (CiA 301 mapping entries: index << 16 | sub << 8 | bits).
constexpr std::uint32_t kRpdoMap1 = 0x62000108;  // 0x6200:01 digital outputs, 8 bits
constexpr std::uint32_t kRpdoMap2 = 0x64110110;  // 0x6411:01 wire-feed set point, 16 bits
constexpr std::uint32_t kTpdoMap1 = 0x60000108;  // 0x6000:01 digital inputs, 8 bits
constexpr std::uint32_t kTpdoMap2 = 0x64010110;  // 0x6401:01 welding current, 16 bits

}  // namespace

ObjectDictionary make_power_source_dictionary(std::uint8_t id) {
  using DT = DataType;
  using AC = Access;
  ObjectDictionary od;
  OdBuilder b{od};
  auto entry = [&b](auto&&... a) -> OdEntry& { return b.entry(a...); };
  auto var = [&b](auto&&... a) -> OdEntry& { return b.var(a...); };
  auto limit = &OdBuilder::limit;
  auto highest = [&](std::uint16_t index, ObjectCode code, const char* name, std::uint8_t n,
                     AC access = AC::ReadOnly) {
    od.add_object(index, code, name);
    entry(index, 0, "Highest sub-index supported", DT::Unsigned8, access, n);
  };

  var(0x1000, "Device type", DT::Unsigned32, AC::ReadOnly, co::kPowerSourceDeviceType);
  var(0x1001, "Error register", DT::Unsigned8, AC::ReadOnly, 0, true);
  var(0x1005, "COB-ID SYNC", DT::Unsigned32, AC::ReadWrite, co::kSyncCobId);
  var(0x1006, "Communication cycle period", DT::Unsigned32, AC::ReadWrite, 0);
  var(0x1008, "Manufacturer device name", DT::VisibleString, AC::ReadOnly, 0).text =
      kPowerSourceName;
  highest(0x1016, ObjectCode::Array, "Consumer heartbeat time", 1);
  entry(0x1016, 1, "Consumer heartbeat time 1", DT::Unsigned32, AC::ReadWrite, 0);
  var(0x1017, "Producer heartbeat time", DT::Unsigned16, AC::ReadWrite, 0);
  highest(0x1018, ObjectCode::Record, "Identity object", 4);
  entry(0x1018, 1, "Vendor-ID", DT::Unsigned32, AC::ReadOnly, kPowerSourceVendorId);
  entry(0x1018, 2, "Product code", DT::Unsigned32, AC::ReadOnly, kPowerSourceProductCode);
  entry(0x1018, 3, "Revision number", DT::Unsigned32, AC::ReadOnly, kPowerSourceRevision);
  entry(0x1018, 4, "Serial number", DT::Unsigned32, AC::ReadOnly, id);
  // Both PDOs are synchronous on every SYNC and nothing else: the range makes the SDO server
  // abort any other transmission type with 0x06090030.
  highest(0x1400, ObjectCode::Record, "RPDO1 communication parameter", 2);
  entry(0x1400, 1, "COB-ID used by RPDO", DT::Unsigned32, AC::ReadWrite, co::rpdo1_cob_id(id));
  limit(entry(0x1400, 2, "Transmission type", DT::Unsigned8, AC::ReadWrite,
              kPowerSourceTransmissionType),
        kPowerSourceTransmissionType, kPowerSourceTransmissionType);
  // The mappings are the device's, fixed: readable so that a master can check them.
  highest(0x1600, ObjectCode::Record, "RPDO1 mapping parameter", 2, AC::Const);
  entry(0x1600, 1, "Application object 1", DT::Unsigned32, AC::Const, kRpdoMap1);
  entry(0x1600, 2, "Application object 2", DT::Unsigned32, AC::Const, kRpdoMap2);
  highest(0x1800, ObjectCode::Record, "TPDO1 communication parameter", 2);
  entry(0x1800, 1, "COB-ID used by TPDO", DT::Unsigned32, AC::ReadWrite, co::tpdo1_cob_id(id));
  limit(entry(0x1800, 2, "Transmission type", DT::Unsigned8, AC::ReadWrite,
              kPowerSourceTransmissionType),
        kPowerSourceTransmissionType, kPowerSourceTransmissionType);
  highest(0x1A00, ObjectCode::Record, "TPDO1 mapping parameter", 2, AC::Const);
  entry(0x1A00, 1, "Application object 1", DT::Unsigned32, AC::Const, kTpdoMap1);
  entry(0x1A00, 2, "Application object 2", DT::Unsigned32, AC::Const, kTpdoMap2);
  highest(co::kDigitalInputs, ObjectCode::Array, "Read input 8-bit", 1);
  entry(co::kDigitalInputs, 1, "Read input 1h to 8h", DT::Unsigned8, AC::ReadOnly, 0, true);
  highest(co::kDigitalOutputs, ObjectCode::Array, "Write output 8-bit", 1);
  limit(
      entry(co::kDigitalOutputs, 1, "Write output 1h to 8h", DT::Unsigned8, AC::ReadWrite, 0, true),
      0, kOutputBits);
  highest(co::kAnalogInputs, ObjectCode::Array, "Read analog input 16-bit", 1);
  entry(co::kAnalogInputs, 1, "Read analog input 1h", DT::Integer16, AC::ReadOnly, 0, true);
  highest(co::kAnalogOutputs, ObjectCode::Array, "Write analog output 16-bit", 1);
  limit(
      entry(co::kAnalogOutputs, 1, "Write analog output 1h", DT::Integer16, AC::ReadWrite, 0, true),
      0, co::kMaxWireFeedCentiMetresPerMinute);
  return od;
}

namespace {

arcsym::hal::sim::PowerSourceModel model_of(const PowerSourceConfig& cfg) {
  arcsym::hal::sim::PowerSourceModel m;
  m.ignition_ns = std::int64_t{std::min(cfg.ignition_ms, kMaxIgnitionMs)} * 1'000'000;
  return m;
}

}  // namespace

PowerSourceNode::PowerSourceNode(const PowerSourceConfig& cfg)
    : id_(cfg.node_id),
      ignition_ms_(std::min(cfg.ignition_ms, kMaxIgnitionMs)),
      od_(make_power_source_dictionary(cfg.node_id)),
      arc_(model_of(cfg)) {
  publish();
}

std::uint8_t PowerSourceNode::outputs() const {
  return static_cast<std::uint8_t>(od_.get(co::kDigitalOutputs, 1));
}

std::int16_t PowerSourceNode::wire_feed() const {
  return static_cast<std::int16_t>(od_.get_signed(co::kAnalogOutputs, 1));
}

std::uint8_t PowerSourceNode::inputs() const {
  // The model knows the source's own fault; a lost master is the node's.
  return in_.digital | (heartbeat_lost_ ? co::arc_in::kFault : 0);
}

std::uint8_t PowerSourceNode::error_register() const {
  std::uint8_t r = 0;
  if (fault_code_ != 0) r |= error_register_for(fault_code_);
  if (heartbeat_lost_) r |= error_register_for(co::emcy_code::kHeartbeatError);
  return r;
}

void PowerSourceNode::publish() {
  od_.set(co::kDigitalInputs, 1, inputs());
  od_.set(co::kAnalogInputs, 1, static_cast<std::uint16_t>(current_a()));
  od_.set(0x1001, 0, error_register());
}

std::int64_t PowerSourceNode::next_deadline_ns() const {
  return hb_.next_deadline_ns(heartbeat_ms(), od_.get(0x1016, 1));
}

void PowerSourceNode::step_arc(std::int64_t now) {
  co::PowerSourceOutputs o{};
  o.digital = outputs();
  o.wire_feed = wire_feed();
  // A source whose master is gone is not operational: nothing strikes, it is not ready.
  in_ = arc_.step(o, now, nmt_ == NmtState::Operational && !heartbeat_lost_);
  publish();
}

void PowerSourceNode::set_outputs(std::uint8_t digital, std::int16_t wire_feed, std::int64_t now) {
  od_.set(co::kDigitalOutputs, 1, digital & kOutputBits);
  od_.set(co::kAnalogOutputs, 1,
          static_cast<std::uint16_t>(
              std::clamp<std::int16_t>(wire_feed, 0, co::kMaxWireFeedCentiMetresPerMinute)));
  step_arc(now);
}

void PowerSourceNode::outputs_off(std::int64_t now) {
  rpdo_pending_ = false;
  set_outputs(0, 0, now);
}

void PowerSourceNode::send_emcy(std::uint16_t code, std::vector<Frame>& out) {
  last_emcy_ = code;
  publish();
  // EMCY is sent in Pre-operational and Operational, not in Stopped (CiA 301 7.2.7.3).
  if (nmt_ == NmtState::Stopped) return;
  co::Emcy e{};
  e.node = id_;
  e.error_code = code;
  e.error_register = error_register();
  out.push_back(co::encode_emcy(e));
  ++counters_.emcys;
}

void PowerSourceNode::power_on(std::int64_t now, std::vector<Frame>& out) {
  reset_application(now);
  reset_communication(now, out);
}

void PowerSourceNode::reset_application(std::int64_t now) {
  od_.reset(0x2000, 0xFFFF);  // the outputs off
  rpdo_pending_ = false;
  step_arc(now);
}

void PowerSourceNode::reset_communication(std::int64_t now, std::vector<Frame>& out) {
  od_.reset(0x1000, 0x1FFF);
  sdo_.reset();
  hb_.reset(now);
  heartbeat_lost_ = false;  // a communication fault; the new start watches afresh
  out.push_back(co::encode_heartbeat(id_, NmtState::BootUp));
  nmt_ = NmtState::PreOperational;
  outputs_off(now);
  // An injected fault is the source's own and outlives the reset: the master hears it again.
  if (fault_code_ != 0) send_emcy(fault_code_, out);
}

void PowerSourceNode::on_frame(const Frame& f, std::int64_t now, std::vector<Frame>& out) {
  if (!co::is_standard_data_frame(f)) return;  // extended, remote, error frames: not ours
  const std::uint32_t id = f.can_id & CAN_SFF_MASK;
  if (id == co::kNmtCobId) return handle_nmt(f, now, out);
  if (id == (od_.get(0x1005, 0) & CAN_SFF_MASK)) {
    if (nmt_ != NmtState::Operational) return;
    // SYNC: no data, or a counter 1..240 (CiA 301 7.2.5).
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
    if (nmt_ == NmtState::Operational) handle_rpdo(f);
    return;
  }
  if ((id & 0x780) == co::kHeartbeatBase) hb_.on_frame(f, id_, od_.get(0x1016, 1), now, counters_);
}

void PowerSourceNode::handle_nmt(const Frame& f, std::int64_t now, std::vector<Frame>& out) {
  co::NmtCommand c{};
  if (!nmt_command_for(f, id_, c, counters_)) return;
  switch (c) {
    case co::NmtCommand::Start:
      nmt_ = NmtState::Operational;
      step_arc(now);
      break;
    case co::NmtCommand::Stop:
      nmt_ = NmtState::Stopped;
      outputs_off(now);
      break;
    case co::NmtCommand::EnterPreOperational: {
      const bool was_operational = nmt_ == NmtState::Operational;
      nmt_ = NmtState::PreOperational;
      if (was_operational)
        outputs_off(now);
      else
        step_arc(now);
      break;
    }
    case co::NmtCommand::ResetNode:
      reset_application(now);
      reset_communication(now, out);
      break;
    case co::NmtCommand::ResetCommunication:
      reset_communication(now, out);
      break;
  }
}

void PowerSourceNode::handle_rpdo(const Frame& f) {
  // The codec knows the bytes; the identifier is the dictionary's (0x1400:1), which the
  // master may have moved from the default 0x200 + node.
  Frame g = f;
  g.can_id = co::rpdo1_cob_id(id_);
  co::PowerSourceOutputs o{};
  if (co::decode_power_source_rpdo(g, id_, o) != DecodeStatus::Ok) {
    ++counters_.malformed;  // not the 3 bytes of the mapping (CiA 301 7.2.2.2)
    return;
  }
  ++counters_.rpdos;
  rpdo_ = o;
  rpdo_pending_ = true;  // the last one before a SYNC takes effect at it
}

void PowerSourceNode::handle_sync(std::int64_t now, std::vector<Frame>& out) {
  ++counters_.syncs;
  // While the master's heartbeat is lost the outputs stay off, whatever PDOs still arrive,
  // until a reset or arc clear ends that fault.
  if (rpdo_pending_ && !heartbeat_lost_) {
    rpdo_pending_ = false;
    set_outputs(rpdo_.digital, rpdo_.wire_feed, now);
  } else {
    rpdo_pending_ = false;
    step_arc(now);
  }
  const std::uint32_t cob = od_.get(0x1800, 1);
  if (cob & kPdoInvalid) return;
  co::PowerSourceInputs in{};
  in.digital = inputs();
  in.current_a = current_a();
  Frame f = co::encode_power_source_tpdo(id_, in);
  f.can_id = cob & CAN_SFF_MASK;  // the dictionary's identifier (0x1800:1)
  out.push_back(f);
  ++counters_.tpdos;
}

void PowerSourceNode::on_tick(std::int64_t now, std::vector<Frame>& out) {
  if (!hb_.on_tick(id_, nmt_, heartbeat_ms(), od_.get(0x1016, 1), now, out, counters_)) return;
  // The master is gone: nobody commands the source any more, so it welds no more.
  heartbeat_lost_ = true;
  outputs_off(now);
  send_emcy(co::emcy_code::kHeartbeatError, out);
}

std::uint32_t PowerSourceNode::sdo_write(OdEntry& e, std::uint32_t v, std::int64_t,
                                         std::int64_t now, std::vector<Frame>&) {
  switch (e.index) {
    case 0x1005:
      if (const std::uint32_t a = check_sync_cob_id(v)) return a;
      break;
    case 0x1016:
      hb_.consumer_written();
      break;
    case 0x1017:
      hb_.producer_written(static_cast<std::uint16_t>(v), now);
      break;
    case 0x1400:
    case 0x1800:
      if (e.subindex == 1) {
        if (const std::uint32_t a = check_pdo_cob_id(e.value, v)) return a;
        if (e.index == 0x1400 && (v & kPdoInvalid)) rpdo_pending_ = false;  // RPDO destroyed
      }
      break;
    case co::kDigitalOutputs:
    case co::kAnalogOutputs:
      // An output written by SDO is in force at once (a service tool testing the gas valve).
      e.value = v;
      step_arc(now);
      return 0;
    default:
      break;
  }
  e.value = v;
  return 0;
}

void PowerSourceNode::inject_no_ignite(std::int64_t now) {
  arc_.inject_no_ignition();
  step_arc(now);
}

bool PowerSourceNode::lose_arc(std::int64_t now) {
  if (!arc_.established()) return false;
  arc_.lose_arc();
  step_arc(now);
  return true;
}

void PowerSourceNode::inject_fault(std::uint16_t code, std::int64_t now, std::vector<Frame>& out) {
  if (code == 0) return;
  fault_code_ = code;
  arc_.inject_fault();
  step_arc(now);
  send_emcy(code, out);
}

void PowerSourceNode::clear_injection(std::int64_t now, std::vector<Frame>& out) {
  const bool faulted = fault();
  arc_.clear();
  fault_code_ = 0;
  heartbeat_lost_ = false;
  step_arc(now);
  if (faulted) send_emcy(co::emcy_code::kErrorReset, out);
}

}  // namespace puma_drives
