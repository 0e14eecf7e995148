#include "arcsym/hal/canopen/power_source.hpp"

#include <cmath>

namespace arcsym::hal::canopen {
namespace {

constexpr std::uint8_t kOutputBits = arc_out::kGas | arc_out::kArcOn | arc_out::kWireInch;

DecodeStatus check(const Frame& f, std::uint32_t id) {
  if (!is_standard_data_frame(f)) return DecodeStatus::NotData;
  if ((f.can_id & CAN_SFF_MASK) != id) return DecodeStatus::WrongId;
  if (f.len != kPowerSourcePdoBytes) return DecodeStatus::WrongLength;
  return DecodeStatus::Ok;
}

}  // namespace

PowerSourceOutputs power_source_outputs(const ArcCommand& c) {
  PowerSourceOutputs o;
  o.digital =
      static_cast<std::uint8_t>((c.gas ? arc_out::kGas : 0) | (c.arc_on ? arc_out::kArcOn : 0) |
                                (c.wire_inch ? arc_out::kWireInch : 0));
  const double centi =
      std::isfinite(c.wire_feed_m_min) ? std::round(c.wire_feed_m_min * 100.0) : 0.0;
  o.wire_feed = centi <= 0.0                                ? std::int16_t{0}
                : centi >= kMaxWireFeedCentiMetresPerMinute ? kMaxWireFeedCentiMetresPerMinute
                                                            : static_cast<std::int16_t>(centi);
  return o;
}

Frame encode_power_source_rpdo(std::uint8_t node, const PowerSourceOutputs& o) {
  Frame f = make_frame(rpdo1_cob_id(node), kPowerSourcePdoBytes);
  f.data[0] = o.digital & kOutputBits;
  put_u16(&f.data[1], static_cast<std::uint16_t>(o.wire_feed));
  return f;
}

DecodeStatus decode_power_source_rpdo(const Frame& f, std::uint8_t node, PowerSourceOutputs& o) {
  if (auto s = check(f, rpdo1_cob_id(node)); s != DecodeStatus::Ok) return s;
  o.digital = f.data[0];
  o.wire_feed = static_cast<std::int16_t>(get_u16(&f.data[1]));
  return DecodeStatus::Ok;
}

Frame encode_power_source_tpdo(std::uint8_t node, const PowerSourceInputs& in) {
  Frame f = make_frame(tpdo1_cob_id(node), kPowerSourcePdoBytes);
  f.data[0] = in.digital;
  put_u16(&f.data[1], static_cast<std::uint16_t>(in.current_a));
  return f;
}

DecodeStatus decode_power_source_tpdo(const Frame& f, std::uint8_t node, PowerSourceInputs& in) {
  if (auto s = check(f, tpdo1_cob_id(node)); s != DecodeStatus::Ok) return s;
  in.digital = f.data[0];
  in.current_a = static_cast<std::int16_t>(get_u16(&f.data[1]));
  return DecodeStatus::Ok;
}

}  // namespace arcsym::hal::canopen
