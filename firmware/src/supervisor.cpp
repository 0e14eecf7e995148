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
                         double min_rcond, double dt) {
  if (core.status == CycleStatus::bad_input || !next.allFinite()) return StopReason::bad_sample;
  if (core.rcond < min_rcond) return StopReason::singularity;
  return check_motion(s, band, prev, prev_rate, next, dt);
}

StopReason check_feedback(const SupervisionLimits& s, const hal::CycleFeedback& fb,
                          const Vec6& commanded) {
  // Over the feedback's axes themselves (no index bound to get wrong); a lost drive outranks a
  // faulted one, and both outrank a following error.
  const auto& axes = fb.axes;
  if (std::any_of(axes.begin(), axes.end(), [](const hal::AxisFeedback& a) { return a.lost; }))
    return StopReason::heartbeat_lost;
  if (std::any_of(axes.begin(), axes.end(), [](const hal::AxisFeedback& a) { return a.fault; }))
    return StopReason::drive_fault;
  int j = 0;
  for (const hal::AxisFeedback& a : axes) {
    if (a.fresh && std::abs(a.position_rad - commanded(j)) > s.max_following_error_rad)
      return StopReason::following_error;
    ++j;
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
  // Every joint at once (whole-vector operations: no index to slip past the sixth joint).
  const double dv = decel * dt;
  const auto r = rate.array();
  Eigen::Array<double, 6, 1> v = (r > 0.0).select((r - dv).max(0.0), (r + dv).min(0.0));
  const Eigen::Array<double, 6, 1> next = theta.array() + v * dt;
  // The ramp would cross the band: stop at it. A joint already outside (drives parked within
  // the margin) goes no further out and is never pulled in with a jump.
  const Eigen::Array<double, 6, 1> lo = band.lo.array().min(theta.array());
  const Eigen::Array<double, 6, 1> hi = band.hi.array().max(theta.array());
  const auto crossed = (next < lo) || (next > hi);
  v = crossed.select(0.0, v);
  theta = next.max(lo).min(hi).matrix();
  rate = v.matrix();
  return (v == 0.0).all();
}

}  // namespace arcsym::firmware
