#include "arcsym/firmware/arc_sequence.hpp"

#include <cmath>

namespace arcsym::firmware {
namespace {

std::uint32_t cycles_of(double seconds, double dt) {
  if (!(seconds > 0.0) || !(dt > 0.0)) return 0;
  const double n = std::ceil(seconds / dt - 1e-9);
  return n >= 4.0e9 ? 4'000'000'000u : static_cast<std::uint32_t>(n);
}

}  // namespace

const char* to_string(ArcState s) {
  switch (s) {
    case ArcState::off:
      return "off";
    case ArcState::preflow:
      return "pre-flow";
    case ArcState::striking:
      return "striking";
    case ArcState::welding:
      return "welding";
    case ArcState::burnback:
      return "burn-back";
    case ArcState::postflow:
      return "post-flow";
  }
  return "?";
}

ArcSequence::ArcSequence(const PowerSourceSettings& s, double dt)
    : present_(s.node != 0),
      preflow_(cycles_of(s.preflow_s, dt)),
      ignition_timeout_(cycles_of(s.ignition_timeout_s, dt)),
      burnback_(cycles_of(s.burnback_s, dt)),
      postflow_(cycles_of(s.postflow_s, dt)),
      default_feed_(s.wire_feed_m_min) {}

void ArcSequence::go(ArcState s) {
  state_ = s;
  in_state_ = 0;
  changed_ = true;
}

hal::ArcCommand ArcSequence::command() const {
  hal::ArcCommand c;
  c.gas = state_ != ArcState::off;
  c.arc_on =
      state_ == ArcState::striking || state_ == ArcState::welding || state_ == ArcState::burnback;
  c.wire_feed_m_min = state_ == ArcState::striking || state_ == ArcState::welding ? feed_ : 0.0;
  return c;
}

void ArcSequence::stop() {
  if (state_ == ArcState::striking || state_ == ArcState::welding) go(ArcState::burnback);
  if (state_ == ArcState::preflow) go(ArcState::postflow);
}

ArcStep ArcSequence::step(bool want, double wire_feed_m_min, const hal::ArcFeedback& fb) {
  ArcStep out;
  changed_ = false;
  if (!present_) return out;  // a dry run: the motion alone
  if (!want) failed_ = false;
  if (in_state_ < 0xFFFFFFFFu) ++in_state_;

  // A source that faults or goes silent ends any arc at once; so does a lost arc.
  if (state_ != ArcState::off && state_ != ArcState::postflow && fb.fault) {
    out.failure = StopReason::arc_fault;
    failed_ = true;
    go(ArcState::postflow);
  } else if (state_ == ArcState::welding && !fb.established) {
    out.failure = StopReason::arc_lost;
    failed_ = true;
    go(ArcState::postflow);
  } else if (state_ == ArcState::striking && in_state_ > ignition_timeout_ && !fb.established) {
    out.failure = StopReason::arc_not_established;
    failed_ = true;
    go(ArcState::postflow);
  } else if (want && !failed_ && fb.fault &&
             (state_ == ArcState::off || state_ == ArcState::postflow)) {
    // Asked to strike with the source in fault: refuse before the gas opens.
    out.failure = StopReason::arc_fault;
    failed_ = true;
  }
  const bool wanted = want && !failed_;  // after a failure: no new strike until want drops

  switch (state_) {
    case ArcState::off:
      if (wanted) {
        feed_ = wire_feed_m_min > 0.0 ? wire_feed_m_min : default_feed_;
        go(preflow_ > 0 ? ArcState::preflow : ArcState::striking);
      }
      break;
    case ArcState::preflow:
      if (!wanted)
        go(ArcState::postflow);
      else if (in_state_ >= preflow_)
        go(ArcState::striking);
      break;
    case ArcState::striking:
      if (!wanted)
        go(ArcState::burnback);
      else if (fb.established)
        go(ArcState::welding);
      break;
    case ArcState::welding:
      if (!wanted) go(burnback_ > 0 ? ArcState::burnback : ArcState::postflow);
      break;
    case ArcState::burnback:
      if (in_state_ >= burnback_) go(ArcState::postflow);
      break;
    case ArcState::postflow:
      if (wanted) {
        feed_ = wire_feed_m_min > 0.0 ? wire_feed_m_min : default_feed_;
        go(ArcState::striking);  // the gas is still flowing: strike at once
      } else if (in_state_ >= postflow_) {
        go(ArcState::off);
      }
      break;
  }
  out.command = command();
  // Along a segment the torch waits for the arc; past its end for the burn-back.
  out.may_travel = want ? state_ == ArcState::welding
                        : state_ != ArcState::burnback && state_ != ArcState::welding &&
                              state_ != ArcState::striking;
  out.changed = changed_;
  return out;
}

}  // namespace arcsym::firmware
