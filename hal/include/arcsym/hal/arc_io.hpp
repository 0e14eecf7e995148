/// \file
/// The welding power source as the cycle sees it, whatever bus carries it: what the controller
/// asks of it (gas, arc on, wire inch, the wire-feed set point) and what it reports (arc
/// established, ready, fault, the welding current). Plain data.
/// Real time: nothing here allocates or throws.
#pragma once

#include <cstdint>

namespace arcsym::hal {

/// What the controller asks of the power source this cycle.
struct ArcCommand {
  bool gas = false;              ///< shielding-gas valve open
  bool arc_on = false;           ///< torch trigger: strike and hold the arc
  bool wire_inch = false;        ///< feed wire without an arc (setting up; never while welding)
  double wire_feed_m_min = 0.0;  ///< wire-feed speed set point [m/min]; 0 stops the wire
};

/// What the power source reported in its last process data (all false without one).
struct ArcFeedback {
  bool present = false;         ///< a power source is configured on this bus
  bool established = false;     ///< current flows: the arc burns
  bool ready = false;           ///< the source is ready to weld
  bool fault = false;           ///< the source reports a fault (input bit or EMCY), or is lost
  bool lost = false;            ///< its heartbeat expired
  bool fresh = false;           ///< its process data arrived since the previous cycle
  std::uint16_t emcy_code = 0;  ///< the last EMCY error code it sent (0: none)
  double current_a = 0.0;       ///< welding current [A]
};

}  // namespace arcsym::hal
