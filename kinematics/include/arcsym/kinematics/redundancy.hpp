/// \file
/// Joint-rate redundancy resolution on the augmented Jacobian (paper eq. 5-6) and the plain
/// six-joint solve it is compared with.
/// Real time: nothing here allocates (fixed-size Eigen types only) or throws, and every loop has a
/// fixed bound.
#pragma once

#include "arcsym/kinematics/lq_solver.hpp"

namespace arcsym {

/// z = 1/2 (theta - theta_bar)^T W (theta - theta_bar) with W = diag(w); w(6) = 0 (virtual joint).
struct LimitObjective {
  Vec7 w = Vec7::Zero();          ///< diagonal of W: 1 / Delta-theta_i^2, virtual joint 0
  Vec7 theta_bar = Vec7::Zero();  ///< mid-joint theta_R or mean-joint theta_Lambda; (6) unused
  double k = 1.0;                 ///< gain of h = -k grad z [rad^2/s]
};

/// z(theta) of eq. 6 (dimensionless with W = 1 / Delta-theta^2); joint 7 does not count.
double objective_value(const LimitObjective& z, const Vec7& theta);
/// grad z = W (theta - theta_bar) [1/rad]; component 6 (virtual joint) is 0.
Vec7 objective_gradient(const LimitObjective& z, const Vec7& theta);

/// Joint rates of one redundancy-resolution solve and its conditioning.
struct RateSolution {
  Vec7 rate = Vec7::Zero();  ///< joint rates; rate(6) is the virtual joint's
  double rcond = 0.0;        ///< conditioning figure of the solved system (see lq_solver.hpp)
  bool damped = false;       ///< the singularity guard acted
};

/// Eq. 5 with h = -k grad z: rate = J_w^+ t + n n^T h, computed from the LQ factors of J_w.
RateSolution resolve_augmented(const Mat6x7& Jw, const Twist& t, const Vec7& theta,
                               const LimitObjective& z, double pivot_floor);

/// The six-joint solve without avoidance: J (first six columns of J_w) theta-dot = t, the
/// full tool frame tracked, the virtual joint held.
RateSolution resolve_six_joint(const Mat6x7& Jw, const Twist& t, double pivot_floor);

}  // namespace arcsym
