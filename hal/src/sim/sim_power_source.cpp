#include "arcsym/hal/sim/sim_power_source.hpp"

#include <cmath>

namespace arcsym::hal::sim {

void SimPowerSource::lose_arc() {
  if (established_) lost_ = true;
  established_ = false;
}

void SimPowerSource::clear() {
  no_ignition_ = false;
  fault_ = false;
  lost_ = false;
}

canopen::PowerSourceInputs SimPowerSource::step(const canopen::PowerSourceOutputs& out,
                                                std::int64_t now_ns, bool operational) {
  const bool trigger = operational && (out.digital & canopen::arc_out::kArcOn) != 0;
  const bool can_strike = trigger && (out.digital & canopen::arc_out::kGas) != 0 &&
                          out.wire_feed > 0 && !fault_ && !no_ignition_ && !lost_;
  if (!trigger) lost_ = false;  // released: the next trigger strikes anew
  if (!can_strike) {
    triggered_ = false;
    established_ = false;
  } else if (!triggered_) {
    triggered_ = true;
    trigger_ns_ = now_ns;
  }
  if (triggered_ && now_ns - trigger_ns_ >= model_.ignition_ns) established_ = true;

  canopen::PowerSourceInputs in;
  in.digital = static_cast<std::uint8_t>((established_ ? canopen::arc_in::kEstablished : 0) |
                                         (operational && !fault_ ? canopen::arc_in::kReady : 0) |
                                         (fault_ ? canopen::arc_in::kFault : 0));
  if (established_)
    in.current_a = static_cast<std::int16_t>(
        std::lround(model_.base_current_a + model_.current_per_m_min * (out.wire_feed / 100.0)));
  return in;
}

}  // namespace arcsym::hal::sim
