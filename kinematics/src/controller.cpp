#include "eigen_checked.hpp"

#include <cmath>

#include "arcsym/kinematics/controller.hpp"
#include "arcsym/kinematics/kinematics.hpp"
#include "small_angle.hpp"

namespace arcsym {

Controller make_controller(const ControllerConfig& config) {
  Controller c;
  c.config = config;
  c.objective.w.head<6>() = config.allowable_deviation.cwiseAbs2().cwiseInverse();
  c.objective.w(6) = 0.0;  // the virtual joint has no limit
  c.objective.theta_bar.head<6>() = config.theta_bar;
  c.objective.theta_bar(6) = 0.0;
  c.objective.k = config.k_null;
  c.gain = config.feedback_gain > 0.0 ? config.feedback_gain : 1.0 / config.dt;
  return c;
}

Vec6 pose_error(const Pose& actual, const Pose& desired) {
  Vec6 e;
  e.head<3>() = rotation_vector(desired.R * actual.R.transpose());
  e.tail<3>() = desired.p - actual.p;
  return e;
}

double axis_angle(const Mat3& a, const Mat3& b) {
  const Vec3 za = a.col(2), zb = b.col(2);
  return detail::angle_of(za.cross(zb).norm(), za.dot(zb));
}

CycleResult control_cycle(const Controller& c, const Vec7& theta, const PathSample& desired) {
  CycleResult out;
  const bool finite = theta.allFinite() && desired.pose.R.allFinite() &&
                      desired.pose.p.allFinite() && desired.twist.allFinite();
  // Non-finite input: compute on zeros (same work, no NaN spreading), then hold.
  const Vec7 th = finite ? theta : Vec7::Zero();
  PathSample d = desired;
  if (!finite) d = PathSample{};

  const ChainState s = chain_state(c.config.model.chain, th);
  const Vec6 e = pose_error(s.tool, d.pose);
  const Twist t = d.twist + c.gain * e;
  const RateSolution r = c.config.strategy == Strategy::none
                             ? resolve_six_joint(s.J, t, c.config.pivot_floor)
                             : resolve_augmented(s.J, t, th, c.objective, c.config.pivot_floor);

  out.tool = s.tool;
  out.rcond = r.rcond;
  out.position_error = e.tail<3>().norm();
  out.axis_error = axis_angle(s.tool.R, d.pose.R);
  out.objective = objective_value(c.objective, th);
  if (!finite) {
    out.status = CycleStatus::bad_input;
    out.theta_next = theta;
    out.rate.setZero();
    return out;
  }
  out.status =
      r.rcond < c.config.min_rcond || r.damped ? CycleStatus::near_singular : CycleStatus::ok;
  out.rate = r.rate;
  out.theta_next = th + c.config.dt * r.rate;
  return out;
}

}  // namespace arcsym
