// The previous core code, verbatim apart from names (see cycle_before.hpp).
#include "cycle_before.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace arcsym_before {

using namespace arcsym;

namespace {

Pose rz_rx(const DhRow& row, double theta, double ca, double sa, Trig trig) {
  const double q = theta + row.theta_offset;
  double ct, st;
  if (trig == Trig::core)
    joint_sin_cos(q, st, ct);
  else
    ct = std::cos(q), st = std::sin(q);
  Pose T;
  T.R << ct, -st * ca, st * sa,  //
      st, ct * ca, -ct * sa,     //
      0.0, sa, ca;
  T.p << row.a * ct, row.a * st, row.b;
  return T;
}

template <int N>
struct Reflectors {
  Eigen::Matrix<double, N, 6> v = Eigen::Matrix<double, N, 6>::Zero();
  Eigen::Matrix<double, 6, 1> beta = Eigen::Matrix<double, 6, 1>::Zero();
  void apply(int k, Eigen::Matrix<double, N, 1>& u) const {
    double d = 0.0;
    for (int j = k; j < N; ++j) d += v(j, k) * u(j);
    d *= beta(k);
    for (int j = k; j < N; ++j) u(j) -= d * v(j, k);
  }
  void apply_q(Eigen::Matrix<double, N, 1>& u) const {
    for (int k = 5; k >= 0; --k) apply(k, u);
  }
};

double axis_angle_before(const Mat3& a, const Mat3& b) {
  const Vec3 za = a.col(2), zb = b.col(2);
  return std::atan2(za.cross(zb).norm(), za.dot(zb));
}

}  // namespace

ChainState chain_state(const DhChain& chain, const Vec7& theta, Trig trig) {
  Vec3 origin[kChainJoints];
  Vec3 axis[kChainJoints];
  Pose T;
  for (int i = 0; i < kChainJoints; ++i) {
    origin[i] = T.p;
    axis[i] = T.R.col(2);
    const Pose A = rz_rx(chain.rows()[static_cast<std::size_t>(i)], theta(i), chain.cos_alpha(i),
                         chain.sin_alpha(i), trig);
    T.p += T.R * A.p;
    T.R = T.R * A.R;
  }
  ChainState s;
  s.tool = T;
  for (int i = 0; i < kChainJoints; ++i) {
    s.J.block<3, 1>(0, i) = axis[i];
    s.J.block<3, 1>(3, i) = axis[i].cross(T.p - origin[i]);
  }
  return s;
}

LqSolution<7> lq_solve7(const Mat6x7& J, const Vec6& t, double pivot_floor) {
  constexpr int N = 7;
  using VecN = Eigen::Matrix<double, N, 1>;
  Eigen::Matrix<double, 6, N> A = J;
  Reflectors<N> h;
  for (int k = 0; k < 6; ++k) {
    double norm2 = 0.0;
    for (int j = k; j < N; ++j) norm2 += A(k, j) * A(k, j);
    const double norm = std::sqrt(norm2);
    const double x0 = A(k, k);
    const double alpha = x0 >= 0.0 ? -norm : norm;
    for (int j = k; j < N; ++j) h.v(j, k) = A(k, j);
    h.v(k, k) = x0 - alpha;
    const double vtv = 2.0 * norm * (norm + std::abs(x0));
    h.beta(k) = vtv > 0.0 ? 2.0 / vtv : 0.0;
    for (int i = k; i < 6; ++i) {
      double d = 0.0;
      for (int j = k; j < N; ++j) d += A(i, j) * h.v(j, k);
      d *= h.beta(k);
      for (int j = k; j < N; ++j) A(i, j) -= d * h.v(j, k);
    }
  }
  const double rho = std::max(pivot_floor, std::numeric_limits<double>::min());
  const double rho2 = rho * rho;
  LqSolution<N> s;
  VecN y = VecN::Zero();
  double min_pivot = std::numeric_limits<double>::infinity();
  double max_pivot = 0.0;
  for (int i = 0; i < 6; ++i) {
    double r = t(i);
    for (int j = 0; j < i; ++j) r -= A(i, j) * y(j);
    const double l = A(i, i);
    const double denom = std::max(l * l, rho2);
    y(i) = r * l / denom;
    const double a = std::abs(l);
    min_pivot = std::min(min_pivot, a);
    max_pivot = std::max(max_pivot, a);
  }
  s.damped = min_pivot < rho;
  s.min_pivot = min_pivot;
  s.rcond = max_pivot > 0.0 ? min_pivot / max_pivot : 0.0;
  s.x = y;
  h.apply_q(s.x);
  s.null = VecN::Zero();
  s.null(N - 1) = 1.0;
  h.apply_q(s.null);
  return s;
}

RateSolution resolve_augmented(const Mat6x7& Jw, const Twist& t, const Vec7& theta,
                               const LimitObjective& z, double pivot_floor) {
  const LqSolution<7> lq = arcsym_before::lq_solve7(Jw, t, pivot_floor);
  const Vec7 h = -z.k * objective_gradient(z, theta);
  RateSolution r;
  r.rate = lq.x + lq.null * lq.null.dot(h);
  r.rcond = lq.rcond;
  r.damped = lq.damped;
  return r;
}

CycleResult control_cycle(const Controller& c, const Vec7& theta, const PathSample& desired,
                          Trig trig) {
  CycleResult out;
  const bool finite = theta.allFinite() && desired.pose.R.allFinite() &&
                      desired.pose.p.allFinite() && desired.twist.allFinite();
  const Vec7 th = finite ? theta : Vec7::Zero();
  PathSample d = desired;
  if (!finite) d = PathSample{};
  const ChainState s = arcsym_before::chain_state(c.config.model.chain.dh(), th, trig);
  const Vec6 e = pose_error(s.tool, d.pose);
  const Twist t = d.twist + c.gain * e;
  const RateSolution r =
      arcsym_before::resolve_augmented(s.J, t, th, c.objective, c.config.pivot_floor);
  out.tool = s.tool;
  out.rcond = r.rcond;
  out.position_error = e.tail<3>().norm();
  out.axis_error = axis_angle_before(s.tool.R, d.pose.R);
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

}  // namespace arcsym_before
