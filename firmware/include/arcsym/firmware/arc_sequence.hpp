/// \file
/// ArcSequence: what the welding power source is told, cycle by cycle, around a seam, and when
/// the torch may travel. Pure logic on the cycle's time: no bus, no clock.
///
///   off --want--> preflow (gas) --preflow_s--> striking (gas, arc on, wire) --established-->
///   welding --not wanted--> burnback (gas, arc on, wire stopped) --burnback_s--> postflow (gas)
///   --postflow_s--> off
///
/// Failures end the arc at once (trigger released, wire stopped, gas kept for the post-flow):
/// no "arc established" within ignition_timeout_s of the strike, the arc lost while welding, a
/// fault of the source (its fault input, an EMCY, its heartbeat lost). The torch may travel
/// along an arc segment only while the arc burns (welding), and past its end only once the
/// burn-back is over, so the travel waits at both ends of every segment.
/// Without a power source the sequence never leaves off and the torch always travels: a path
/// with arc segments is run as a dry run, the motion alone.
/// Real time: nothing here allocates or throws, and every call is bounded.
#pragma once

#include <cstdint>

#include "arcsym/firmware/controller_status.hpp"
#include "arcsym/firmware/weldctl_config.hpp"
#include "arcsym/hal/arc_io.hpp"

namespace arcsym::firmware {

/// Where the arc stands.
enum class ArcState : std::uint8_t { off, preflow, striking, welding, burnback, postflow };

/// The state's name ("burn-back"), a static string.
const char* to_string(ArcState s);

/// What one step of the sequence gives the cycle.
struct ArcStep {
  hal::ArcCommand command{};              ///< for the power source, from the next cycle on
  bool may_travel = true;                 ///< the torch may take the next path sample
  StopReason failure = StopReason::none;  ///< the arc failed this cycle (stop the run)
  bool changed = false;                   ///< the state changed this cycle (for the log)
};

/// The arc's sequence over a run. Fixed storage; never allocates or throws.
class ArcSequence {
 public:
  /// A sequence with the timing of `s` at a cycle of dt seconds (the counts are rounded up).
  ArcSequence(const PowerSourceSettings& s, double dt);

  /// One cycle: `want` says whether the path asks for the arc now (its segment's set point
  /// `wire_feed_m_min`, <= 0 for the configured default), `fb` is what the source reported.
  /// With `want` false after a failure the sequence runs down (post-flow) and stays off until
  /// want is false for a cycle: a failed arc is not retried on its own.
  ArcStep step(bool want, double wire_feed_m_min, const hal::ArcFeedback& fb);

  /// Ends the arc as a stop does: welding or striking goes to burn-back (the wire stops, the
  /// arc burns the wire back, then the post-flow), preflow to post-flow.
  void stop();

  ArcState state() const { return state_; }  ///< where the arc stands
  /// Cycles spent in the current state.
  std::uint32_t cycles_in_state() const { return in_state_; }
  bool present() const { return present_; }  ///< a power source is configured

 private:
  void go(ArcState s);
  hal::ArcCommand command() const;

  bool present_ = false;
  std::uint32_t preflow_ = 0;
  std::uint32_t ignition_timeout_ = 0;
  std::uint32_t burnback_ = 0;
  std::uint32_t postflow_ = 0;
  double default_feed_ = 0.0;
  double feed_ = 0.0;
  ArcState state_ = ArcState::off;
  std::uint32_t in_state_ = 0;
  bool failed_ = false;  // until want goes false: no new strike
  bool changed_ = false;
};

}  // namespace arcsym::firmware
