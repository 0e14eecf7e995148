/// \file
/// SimPowerSource: what a welding power source does with its outputs, as time passes, without
/// any bus: the arc strikes a fixed ignition time after the trigger is applied with gas and wire,
/// burns with a current that follows the wire feed, and goes out when the trigger is released.
/// Faults are injected by the caller: an arc that never strikes, an arc lost while it burns, a
/// fault of the source. The simulated drives (SimDriveBus) and the CANopen emulator of the power
/// source both run this model, so the controller meets the same source on either bus.
/// Real time: nothing here allocates or throws, and every call is bounded.
#pragma once

#include <cstdint>

#include "arcsym/hal/canopen/power_source.hpp"

namespace arcsym::hal::sim {

/// The simulated source's parameters.
struct PowerSourceModel {
  std::int64_t ignition_ns = 120'000'000;  ///< trigger (with gas and wire) to arc established
  double base_current_a = 30.0;            ///< current of a burning arc at no wire feed [A]
  double current_per_m_min = 20.0;         ///< current per m/min of wire feed [A]
};

/// One welding power source's behaviour over time. Fixed storage; never allocates or throws.
class SimPowerSource {
 public:
  /// A source with the given behaviour, off, no fault injected.
  explicit SimPowerSource(const PowerSourceModel& model = {}) : model_(model) {}

  /// Applies the outputs at time now (a SYNC) and returns the inputs the source reports then.
  /// `operational`: the node runs (its NMT state, its master heard); otherwise every output is
  /// off and ready is false.
  canopen::PowerSourceInputs step(const canopen::PowerSourceOutputs& out, std::int64_t now_ns,
                                  bool operational);

  /// The arc never strikes until clear().
  void inject_no_ignition() { no_ignition_ = true; }
  /// A burning arc goes out now; it strikes again only when the trigger is released and applied.
  void lose_arc();
  /// The source faults: the arc goes out, the fault input is set, nothing strikes until clear().
  void inject_fault() { fault_ = true; }
  /// Ends every injected fault.
  void clear();

  bool faulted() const { return fault_; }                   ///< a fault is injected
  bool no_ignition() const { return no_ignition_; }         ///< the arc is kept from striking
  bool established() const { return established_; }         ///< the arc burns
  const PowerSourceModel& model() const { return model_; }  ///< the parameters

 private:
  PowerSourceModel model_;
  bool no_ignition_ = false;
  bool fault_ = false;
  bool lost_ = false;       // lost while burning: waits for the trigger to be released
  bool triggered_ = false;  // the trigger was applied with gas and wire
  std::int64_t trigger_ns_ = 0;
  bool established_ = false;
};

}  // namespace arcsym::hal::sim
