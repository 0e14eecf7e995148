#include "arcsym/firmware/path_validator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>

#include "arcsym/kinematics/initial_configuration.hpp"
#include "arcsym/kinematics/kinematics.hpp"

namespace arcsym::firmware {

namespace {

int worst(const Vec6& excess) {
  int j = 0;
  excess.maxCoeff(&j);
  return j;
}

}  // namespace

const char* to_string(PathFault f) {
  switch (f) {
    case PathFault::none:
      return "none";
    case PathFault::not_finite:
      return "not finite";
    case PathFault::zero_axis:
      return "zero tool axis";
    case PathFault::position_jump:
      return "position jump";
    case PathFault::axis_jump:
      return "axis jump";
    case PathFault::unreachable:
      return "unreachable";
    case PathFault::start_outside_band:
      return "start outside the joint band";
    case PathFault::joint_limit:
      return "joint limit";
    case PathFault::velocity_limit:
      return "velocity limit";
    case PathFault::acceleration_limit:
      return "acceleration limit";
    case PathFault::singularity:
      return "singularity";
    case PathFault::tracking_error:
      return "tracking error";
    case PathFault::empty:
      return "empty path";
    case PathFault::arc_while_moving:
      return "arc switched while moving";
  }
  return "?";
}

namespace {

ControllerConfig augmented(ControllerConfig c) {
  if (c.strategy == Strategy::none) c.strategy = Strategy::mid;
  return c;
}

}  // namespace

PathValidator::PathValidator(const WeldctlConfig& config, const ValidatorTolerances& tol)
    : core_(make_controller(controller_config(config))),
      free_roll_(make_controller(augmented(controller_config(config)))),
      limits_(config.supervision),
      band_(command_band(config.cell.model.limits, config.supervision.limit_margin_rad)),
      placement_(config.placement),
      tol_(tol),
      dt_(config.controller.dt) {}

Vec3 first_frame_x_axis(const RobotModel& model, const Pose& placement, const Vec7& current) {
  // The first frame's rotation about q is free; start from the tool's present x axis (in the
  // part frame) so a six-joint strategy, which tracks the whole frame, turns the least.
  const Pose tool = forward_kinematics(model.chain, current);
  return placement.R.transpose() * tool.R.col(0);
}

void PathValidator::begin(const Vec7& current) {
  current_ = current;
  seed_ = current;
  start_theta_ = current;
  started_ = false;
  frames_ = FrameStream{};
  have_last_ = false;
  inputs_ = 0;
  arc_count_ = 0;
  arc_next_ = 0;
  arc_on_ = false;
  figures_ = ValidationFigures{};
  fault_ = PathFault::none;
  fault_index_ = 0;
  reason_[0] = '\0';
  frames_.x_hint = first_frame_x_axis(core_.config.model, placement_, current);
}

void PathValidator::reject(PathFault f, std::uint32_t index, const char* fmt, ...) {
  fault_ = f;
  fault_index_ = index;
  const int head = std::snprintf(reason_, sizeof reason_, "sample %u: ", index);
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(reason_ + head, sizeof reason_ - static_cast<std::size_t>(head), fmt, ap);
  va_end(ap);
}

bool PathValidator::check_input(const Vec3& p, const Vec3& q, std::uint32_t index) {
  if (!p.allFinite() || !q.allFinite()) {
    reject(PathFault::not_finite, index, "not a finite number in p or q");
    return false;
  }
  if (q.norm() < 1e-9) {
    reject(PathFault::zero_axis, index, "tool axis q has zero length");
    return false;
  }
  const Vec3 qn = q.normalized();
  if (have_last_) {
    const double step = (p - last_p_).norm();
    const double turn = std::atan2(last_q_.cross(qn).norm(), last_q_.dot(qn));
    figures_.max_position_step = std::max(figures_.max_position_step, step);
    figures_.max_axis_step = std::max(figures_.max_axis_step, turn);
    if (step > limits_.max_position_jump_m) {
      reject(PathFault::position_jump, index,
             "tip jumps %.6g m from the previous sample (limit %.6g m)", step,
             limits_.max_position_jump_m);
      return false;
    }
    if (turn > limits_.max_axis_jump_rad) {
      reject(PathFault::axis_jump, index,
             "tool axis turns %.6g rad from the previous sample (limit %.6g rad)", turn,
             limits_.max_axis_jump_rad);
      return false;
    }
  }
  last_p_ = p;
  last_q_ = qn;
  have_last_ = true;
  return true;
}

bool PathValidator::solve_start(const PathSample& base, std::uint32_t index) {
  const IkResult ik = solve_initial_configuration(core_, base.pose, seed_);
  if (!ik.converged &&
      (ik.position_error > tol_.ik_tolerance || ik.axis_error > tol_.ik_tolerance)) {
    reject(PathFault::unreachable, index,
           "first pose unreachable from the current joints: tip error %.3g m, axis error %.3g rad "
           "after %d iterations",
           ik.position_error, ik.axis_error, ik.iterations);
    return false;
  }
  const Vec6 th = ik.theta.head<6>();
  const Vec6 below = band_.lo - th, above = th - band_.hi;
  if ((below.array() > 0.0).any() || (above.array() > 0.0).any()) {
    const int j = worst(below.cwiseMax(above));
    reject(
        PathFault::start_outside_band, index,
        "start configuration puts joint %d at %.4f rad, outside [%.4f, %.4f] (limits minus margin)",
        j + 1, th(j), band_.lo(j), band_.hi(j));
    return false;
  }
  start_theta_ = ik.theta;
  motion_.theta = th;
  motion_.virtual_joint = ik.theta(6);
  motion_.rate.setZero();  // the cycle's approach ends at rest
  figures_.min_margin = limit_margins(core_.config.model.limits, th);
  started_ = true;
  return true;
}

void PathValidator::explain_stop(StopReason why, std::uint32_t index, const Vec6& next,
                                 const Vec6& rate, const Vec6& accel, const CycleResult& r) {
  switch (why) {
    case StopReason::bad_sample:
      reject(PathFault::not_finite, index, "the core produced a non-finite command");
      return;
    case StopReason::singularity:
      reject(PathFault::singularity, index, "conditioning %.3g below the floor %.3g (singularity)",
             r.rcond, core_.config.min_rcond);
      return;
    case StopReason::joint_limit: {
      const int j = worst((band_.lo - next).cwiseMax(next - band_.hi));
      reject(PathFault::joint_limit, index,
             "joint %d would reach %.4f rad, outside [%.4f, %.4f] (limits minus margin)", j + 1,
             next(j), band_.lo(j), band_.hi(j));
      return;
    }
    case StopReason::velocity_limit: {
      const int j = worst(rate.cwiseAbs() - limits_.max_velocity);
      reject(PathFault::velocity_limit, index, "joint %d rate %.4g rad/s beyond %.4g rad/s", j + 1,
             std::abs(rate(j)), limits_.max_velocity(j));
      return;
    }
    case StopReason::acceleration_limit: {
      const int j = worst(accel.cwiseAbs() - limits_.max_acceleration);
      reject(PathFault::acceleration_limit, index,
             "joint %d acceleration %.4g rad/s^2 beyond %.4g rad/s^2%s", j + 1, std::abs(accel(j)),
             limits_.max_acceleration(j), index == 0 ? " (starting from rest: add a ramp)" : "");
      return;
    }
    default:
      reject(PathFault::tracking_error, index, "supervision stop: %s", to_string(why));
      return;
  }
}

bool PathValidator::set_arc_segments(const ArcSegment* segments, std::size_t count, char* why,
                                     std::size_t cap) {
  if (inputs_ > 0) return std::snprintf(why, cap, "arc segments after the first sample"), false;
  if (count > kMaxArcSegments)
    return std::snprintf(why, cap, "%zu arc segments, at most %zu", count, kMaxArcSegments), false;
  for (std::size_t k = 0; k < count; ++k) {
    const ArcSegment& s = segments[k];
    if (s.end <= s.first)
      return std::snprintf(why, cap, "arc segment %zu is empty (samples %u to %u)", k + 1, s.first,
                           s.end),
             false;
    if (k > 0 && s.first < segments[k - 1].end)
      return std::snprintf(why, cap,
                           "arc segment %zu (from sample %u) overlaps or precedes the "
                           "one before (to sample %u)",
                           k + 1, s.first, segments[k - 1].end),
             false;
    if (!(s.wire_feed_m_min >= 0.0 && s.wire_feed_m_min <= 30.0))
      return std::snprintf(why, cap, "arc segment %zu: wire feed %.3g m/min outside [0, 30]", k + 1,
                           s.wire_feed_m_min),
             false;
  }
  std::copy_n(segments, count, arc_.begin());
  arc_count_ = count;
  arc_next_ = 0;
  return true;
}

bool PathValidator::dry_run(const PathSample& base, std::uint32_t index, bool last,
                            RingSample& out) {
  if (!started_ && !solve_start(base, index)) return false;
  // The arc this sample wants; segments are in order and samples come in order.
  const ArcSegment* const segments = arc_.data();
  const ArcSegment* const segments_end = segments + arc_count_;
  const ArcSegment* const seg = std::find_if(
      segments + arc_next_, segments_end, [index](const ArcSegment& s) { return index < s.end; });
  arc_next_ = static_cast<std::size_t>(seg - segments);
  const bool arc = seg != segments_end && index >= seg->first;
  if (arc != arc_on_) {
    // The cycle waits here for the power source, at rest: its rate drops to zero in one cycle.
    // Faster than one cycle at the acceleration limit can stop; the message names the joint
    // furthest beyond that.
    const Vec6 excess = motion_.rate.cwiseAbs() - limits_.max_acceleration * dt_;
    Eigen::Index j = 0;
    if (excess.maxCoeff(&j) > 0.0) {
      reject(PathFault::arc_while_moving, index,
             "the arc switches %s while joint %d moves at %.3g rad/s: an arc starts and ends "
             "with the torch at rest (ramp the motion to rest there)",
             arc ? "on" : "off", static_cast<int>(j) + 1, motion_.rate(j));
      return false;
    }
    motion_.rate.setZero();
    arc_on_ = arc;
  }
  // The step WeldController::step_path will take with this sample.
  const PathStep step = plan_path_step(core_, limits_, band_, motion_, base, dt_);
  const CycleResult& r = step.core;
  const Vec6& next = step.next;
  const Vec6& rate = step.rate;
  const Vec6 accel = (rate - motion_.rate) / dt_;
  if (step.verdict != StopReason::none) {
    explain_stop(step.verdict, index, next, rate, accel, r);
    return false;
  }
  if (r.position_error > tol_.max_position_error || r.axis_error > tol_.max_axis_error) {
    reject(PathFault::tracking_error, index,
           "the core cannot follow: tip error %.3g m (tolerance %.3g), axis error %.3g rad (%.3g)",
           r.position_error, tol_.max_position_error, r.axis_error, tol_.max_axis_error);
    return false;
  }
  ValidationFigures& f = figures_;
  f.min_margin = f.min_margin.cwiseMin(limit_margins(core_.config.model.limits, next));
  f.max_rate = f.max_rate.cwiseMax(rate.cwiseAbs());
  f.max_acceleration = f.max_acceleration.cwiseMax(accel.cwiseAbs());
  f.max_position_error = std::max(f.max_position_error, r.position_error);
  f.max_axis_error = std::max(f.max_axis_error, r.axis_error);
  f.min_rcond = std::min(f.min_rcond, r.rcond);
  ++f.samples;
  take_path_step(motion_, step);
  out.sample = base;
  out.index = index;
  out.last = last;
  out.arc = arc;
  out.wire_feed_m_min = arc ? static_cast<float>(arc_[arc_next_].wire_feed_m_min) : 0.0F;
  return true;
}

FirstFrame PathValidator::first_frame(const Vec7& current, const PartSample& first) const {
  FirstFrame f;
  f.x_axis = first_frame_x_axis(core_.config.model, placement_, current);
  f.seed = current;
  // A five-DOF sample leaves the roll about q free, but the six-joint strategy tracks the whole
  // frame, so the roll decides whether the start is reachable at all. Let the augmented chain
  // choose it (its virtual joint is the roll): solve there, then read the frame the six robot
  // joints give with the virtual joint where the six-joint run holds it. Same tip and axis,
  // the roll a six-joint posture reaches, and that posture seeds the start solve.
  if (core_.config.strategy != Strategy::none) return f;
  Pose target;
  target.p = placement_.R * first.p + placement_.p;
  target.R = frame_about_axis(placement_.R * first.q, placement_.R * f.x_axis);
  const IkResult ik = solve_initial_configuration(free_roll_, target, current);
  if (!ik.converged && (ik.position_error > tol_.ik_tolerance || ik.axis_error > tol_.ik_tolerance))
    return f;  // the start solve will report it
  f.seed.head<6>() = ik.theta.head<6>();
  f.seed(6) = current(6);
  f.x_axis = first_frame_x_axis(core_.config.model, placement_, f.seed);
  return f;
}

bool PathValidator::push(const PartSample& s, RingSample& out) {
  if (rejected()) return false;
  const std::uint32_t index = inputs_++;
  if (!check_input(s.p, s.q, index)) return false;
  if (index == 0) {
    const FirstFrame f = first_frame(current_, s);
    frames_.x_hint = f.x_axis;
    seed_ = f.seed;
  }
  // The pending sample's twist is the forward difference to this one.
  PathSample prev;
  const bool emitted = push_frame(frames_, complete_frame(frames_, s.p, s.q), dt_, prev) &&
                       dry_run(to_base_frame(placement_, prev), index - 1, false, out);
  if (rejected()) frames_.has_pending = false;
  return emitted;
}

bool PathValidator::push_complete(const PathSample& in_part, RingSample& out) {
  if (rejected()) return false;
  const std::uint32_t index = inputs_++;
  if (!check_input(in_part.pose.p, in_part.pose.R.col(2), index)) return false;
  if (!in_part.pose.R.allFinite() || !in_part.twist.allFinite()) {
    reject(PathFault::not_finite, index, "not a finite number in the frame or twist");
    return false;
  }
  return dry_run(to_base_frame(placement_, in_part), index, false, out);
}

bool PathValidator::finish(RingSample& out) {
  if (rejected()) return false;
  if (inputs_ == 0) {
    reject(PathFault::empty, 0, "the path has no samples");
    return false;
  }
  PathSample last;                                  // no successor: arrive and stay (zero twist)
  if (!finish_frames(frames_, last)) return false;  // push_complete(): every sample is out
  return dry_run(to_base_frame(placement_, last), inputs_ - 1, true, out);
}

void PathValidator::summary(char* out, std::size_t n) const {
  const ValidationFigures& f = figures_;
  const Vec7& s = start_theta_;
  std::snprintf(out, n,
                "%u samples; start_theta [%.4f %.4f %.4f %.4f %.4f %.4f %.4f] rad; min margin "
                "[%.3f %.3f %.3f %.3f %.3f %.3f] rad; max rate [%.3f %.3f %.3f %.3f %.3f %.3f] "
                "rad/s; max accel [%.3g %.3g %.3g %.3g %.3g %.3g] rad/s^2; max tip error %.2g m; "
                "min rcond %.3g",
                f.samples, s(0), s(1), s(2), s(3), s(4), s(5), s(6), f.min_margin(0),
                f.min_margin(1), f.min_margin(2), f.min_margin(3), f.min_margin(4), f.min_margin(5),
                f.max_rate(0), f.max_rate(1), f.max_rate(2), f.max_rate(3), f.max_rate(4),
                f.max_rate(5), f.max_acceleration(0), f.max_acceleration(1), f.max_acceleration(2),
                f.max_acceleration(3), f.max_acceleration(4), f.max_acceleration(5),
                f.max_position_error, f.min_rcond);
}

}  // namespace arcsym::firmware
