#include "eigen_checked.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "arcsym/kinematics/initial_configuration.hpp"
#include "arcsym/kinematics/kinematics.hpp"

namespace arcsym {

namespace {

/// Revolute joints repeat every 2 pi: take each one to within pi of theta-bar, where z measures.
Vec7 wrap_near(const Vec7& theta, const Vec7& bar) {
  Vec7 out;
  for (int i = 0; i < kChainJoints; ++i)
    out(i) = bar(i) + std::remainder(theta(i) - bar(i), 2.0 * std::numbers::pi);
  return out;
}

IkResult newton(const Controller& c, const Pose& target, const Vec7& seed,
                const IkOptions& options) {
  IkResult r;
  Vec7 theta = seed;
  const bool augmented = c.config.strategy != Strategy::none;
  for (int it = 0; it < options.max_iterations; ++it) {
    const ChainState s = chain_state(c.config.model.chain, theta);
    const Vec6 e = pose_error(s.tool, target);
    Vec7 step;
    double null_residual = 0.0;
    if (augmented) {
      const LqSolution<7> lq = lq_solve<7>(s.J, e, c.config.pivot_floor);
      // Newton step on the z-descent along the self-motion: minimise z(theta + n s) in s.
      const Vec7 g = objective_gradient(c.objective, theta);
      const double curvature = lq.null.dot(c.objective.w.cwiseProduct(lq.null));
      const double slope = lq.null.dot(g);
      const double s_null = curvature > 1e-12 ? -options.null_step * slope / curvature : 0.0;
      step = lq.x + lq.null * s_null;
      null_residual = std::abs(slope) * std::sqrt(std::max(curvature, 0.0));
    } else {
      const LqSolution<6> lq = lq_solve<6>(s.J.leftCols<6>(), e, c.config.pivot_floor);
      step.head<6>() = lq.x;
      step(6) = 0.0;
    }
    r.iterations = it + 1;
    r.position_error = e.tail<3>().norm();
    r.axis_error = axis_angle(s.tool.R, target.R);
    if (e.norm() < options.tolerance && null_residual < options.tolerance) {
      r.converged = true;
      break;
    }
    const double biggest = step.cwiseAbs().maxCoeff();
    if (biggest > options.max_step) step *= options.max_step / biggest;
    theta += step;
  }
  r.theta = theta;
  return r;
}

}  // namespace

IkResult solve_initial_configuration(const Controller& c, const Pose& target, const Vec7& seed,
                                     const IkOptions& options) {
  // Solve, bring every joint to its 2-pi equivalent nearest theta-bar (z is not periodic, the
  // robot is), and solve again from there so the null-space descent settles in that branch.
  const Vec7 bar = c.objective.theta_bar;
  IkResult first = newton(c, target, seed, options);
  IkResult second = newton(c, target, wrap_near(first.theta, bar), options);
  second.iterations += first.iterations;
  second.theta = wrap_near(second.theta, bar);
  return second;
}

}  // namespace arcsym
