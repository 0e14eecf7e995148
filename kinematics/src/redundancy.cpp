#include "eigen_checked.hpp"

#include "arcsym/kinematics/redundancy.hpp"

namespace arcsym {

double objective_value(const LimitObjective& z, const Vec7& theta) {
  const Vec7 d = theta - z.theta_bar;
  return 0.5 * d.dot(z.w.cwiseProduct(d));
}

Vec7 objective_gradient(const LimitObjective& z, const Vec7& theta) {
  return z.w.cwiseProduct(theta - z.theta_bar);
}

RateSolution resolve_augmented(const Mat6x7& Jw, const Twist& t, const Vec7& theta,
                               const LimitObjective& z, double pivot_floor) {
  const LqSolution<7> lq = lq_solve<7>(Jw, t, pivot_floor);
  const Vec7 h = -z.k * objective_gradient(z, theta);
  RateSolution r;
  // (1 - J^+ J) h = n n^T h: the projector on a one-dimensional null space, never formed.
  r.rate = lq.x + lq.null * lq.null.dot(h);
  r.rcond = lq.rcond;
  r.damped = lq.damped;
  return r;
}

RateSolution resolve_six_joint(const Mat6x7& Jw, const Twist& t, double pivot_floor) {
  const Mat6 J = Jw.leftCols<6>();
  const LqSolution<6> lq = lq_solve<6>(J, t, pivot_floor);
  RateSolution r;
  r.rate.head<6>() = lq.x;
  r.rate(6) = 0.0;
  r.rcond = lq.rcond;
  r.damped = lq.damped;
  return r;
}

}  // namespace arcsym
