#include "arcsym/firmware/supervisor.hpp"

#include <algorithm>
#include <cmath>

namespace arcsym::firmware {

JointBand command_band(const JointLimits& limits, double margin) {
  return {limits.min.array() + margin, limits.max.array() - margin};
}

StopReason check_motion(const SupervisionLimits& s, const JointBand& band, const Vec6& prev,
                        const Vec6& prev_rate, const Vec6& next, double dt) {
  // How far each joint is outside the band (<= 0: inside). A joint may leave the band only
  // back towards it: drives parked within the margin of a limit can still approach a start.
  const Vec6 out_prev = (band.lo - prev).cwiseMax(prev - band.hi);
  const Vec6 out_next = (band.lo - next).cwiseMax(next - band.hi);
  if ((out_next.array() > 0.0 && out_next.array() >= out_prev.array()).any())
    return StopReason::joint_limit;
  const Vec6 rate = (next - prev) / dt;
  if ((rate.cwiseAbs().array() > s.max_velocity.array()).any()) return StopReason::velocity_limit;
  if ((((rate - prev_rate) / dt).cwiseAbs().array() > s.max_acceleration.array()).any())
    return StopReason::acceleration_limit;
  return StopReason::none;
}

StopReason check_command(const SupervisionLimits& s, const JointBand& band, const Vec6& prev,
                         const Vec6& prev_rate, const Vec6& next, const CycleResult& core,
                         double dt) {
  if (core.status == CycleStatus::bad_input || !next.allFinite()) return StopReason::bad_sample;
  if (core.rcond < s.min_rcond) return StopReason::singularity;
  return check_motion(s, band, prev, prev_rate, next, dt);
}

StopReason check_feedback(const SupervisionLimits& s, const hal::CycleFeedback& fb,
                          const Vec6& commanded) {
  for (std::size_t i = 0; i < hal::kAxes; ++i) {
    if (fb.axes[i].lost) return StopReason::heartbeat_lost;
  }
  for (std::size_t i = 0; i < hal::kAxes; ++i) {
    if (fb.axes[i].fault) return StopReason::drive_fault;
  }
  for (std::size_t i = 0; i < hal::kAxes; ++i) {
    const int j = static_cast<int>(i);
    if (fb.axes[i].fresh &&
        std::abs(fb.axes[i].position_rad - commanded(j)) > s.max_following_error_rad)
      return StopReason::following_error;
  }
  return StopReason::none;
}

StopReason fault_stop_reason(const hal::FaultEvent& e) {
  switch (e.kind) {
    case hal::FaultKind::HeartbeatLost:
      return StopReason::heartbeat_lost;
    case hal::FaultKind::BusError:
      return StopReason::bus_error;
    default:
      return StopReason::drive_fault;
  }
}

hal::FaultEvent transport_failure_event(std::int64_t time_ns) {
  hal::FaultEvent e;
  e.kind = hal::FaultKind::BusError;
  e.axis = 0xFF;
  e.node = 0;
  e.detail = 0;
  e.time_ns = time_ns;
  return e;
}

bool controlled_stop_step(const JointBand& band, double decel, double dt, Vec6& theta, Vec6& rate) {
  const double dv = decel * dt;
  bool at_rest = true;
  for (int i = 0; i < 6; ++i) {
    double v = rate(i);
    v = v > 0.0 ? std::max(0.0, v - dv) : std::min(0.0, v + dv);
    double next = theta(i) + v * dt;
    // The ramp would cross the band: stop at it. A joint already outside (drives parked within
    // the margin) goes no further out and is never pulled in with a jump.
    const double lo = std::min(band.lo(i), theta(i)), hi = std::max(band.hi(i), theta(i));
    if (next < lo || next > hi) {
      next = std::clamp(next, lo, hi);
      v = 0.0;
    }
    rate(i) = v;
    theta(i) = next;
    at_rest = at_rest && v == 0.0;
  }
  return at_rest;
}

}  // namespace arcsym::firmware
