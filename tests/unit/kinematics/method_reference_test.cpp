// The method itself (eq. 5 with h = -k grad z, eq. 6) checked against references that share
// none of the core's solver: Orocos KDL's ChainIkSolverVel_pinv_nso on states of a real weld
// (the same chain, W, theta-bar, gain and feedback as tests/bench/bench_cycle.cpp), a
// derivative identity that needs no solver at all (along the self-motion dz/dt = -k |P grad z|^2),
// the textbook J^T (J J^T)^-1 t + (1 - J^+ J) h, and the six-joint solve against a plain 6x6 LU.
//
// A wrong gain, a gradient without W, a null-space term of the wrong sign, or W / theta-bar
// derived wrongly from the configuration each fail every test here.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolvervel_pinv_nso.hpp>
#include <numbers>
#include <vector>

#include "arcsym/kinematics/controller.hpp"
#include "arcsym/kinematics/initial_configuration.hpp"
#include "arcsym/kinematics/kinematics.hpp"
#include "arcsym/kinematics/pipe_bride.hpp"
#include "test_support.hpp"

namespace arcsym {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kRateTolerance = 1e-9;  // rad/s, the benchmark's agreement bound

struct State {
  Vec7 theta;
  PathSample sample;
};

/// `count` states along one pipe-bride turn as the core's own closed loop runs it from the
/// start configuration (the weld the paper reproduces), evenly spread over the turn.
std::vector<State> weld_states(const Controller& c, int count) {
  const PipeBride path;
  Vec7 seed;
  seed << kPi / 2, -kPi / 3, kPi, 0, kPi / 3, 0, 0;
  const IkResult ik = solve_initial_configuration(c, pipe_bride_sample(path, 0).pose, seed);
  EXPECT_TRUE(ik.converged);
  const int cycles = static_cast<int>(std::lround(path.period_s / c.config.dt));
  const int stride = cycles / count;
  std::vector<State> out;
  Vec7 theta = ik.theta;
  for (int k = 0; k < cycles && static_cast<int>(out.size()) < count; ++k) {
    const PathSample d = pipe_bride_sample(path, k * c.config.dt);
    if (k % stride == 0) out.push_back({theta, d});
    theta = control_cycle(c, theta, d).theta_next;
  }
  return out;
}

/// W and theta-bar as the configuration defines them (eq. 6): W_ii = 1 / dev_i^2, W_77 = 0;
/// written out here, not taken from make_controller(), so its derivation is checked too.
Vec7 weights_of(const ControllerConfig& cfg) {
  Vec7 w;
  for (int i = 0; i < 6; ++i)
    w(i) = 1.0 / (cfg.allowable_deviation(i) * cfg.allowable_deviation(i));
  w(6) = 0.0;
  return w;
}

Vec7 theta_bar_of(const ControllerConfig& cfg) {
  Vec7 b;
  b.head<6>() = cfg.theta_bar;
  b(6) = 0.0;
  return b;
}

double z_of(const Vec7& w, const Vec7& bar, const Vec7& theta) {
  double z = 0.0;
  for (int i = 0; i < 7; ++i) z += 0.5 * w(i) * (theta(i) - bar(i)) * (theta(i) - bar(i));
  return z;
}

/// A vector spanning the null space of the 6x7 J without any factorisation of J: the generalised
/// cross product, n_i = (-1)^i det(J without column i). Nonzero exactly when rank J = 6.
Vec7 null_vector(const Mat6x7& J) {
  Vec7 n;
  for (int i = 0; i < 7; ++i) {
    Mat6 m;
    for (int c = 0, k = 0; c < 7; ++c)
      if (c != i) m.col(k++) = J.col(c);
    n(i) = (i % 2 == 0 ? 1.0 : -1.0) * m.determinant();
  }
  return n;
}

// ---------------------------------------------------------------------------------------------
// KDL, built from the same DH table, the rate solved by ChainIkSolverVel_pinv_nso.

KDL::Chain kdl_chain(const DhChain& chain) {
  KDL::Chain c;
  for (const DhRow& r : chain.rows())
    c.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ),
                              KDL::Frame::DH(r.a, r.alpha, r.b, r.theta_offset)));
  return c;
}

/// Rotation vector of R from KDL's quaternion (accurate at the small angles of a tracking error).
KDL::Vector log_map(const KDL::Rotation& R) {
  double x, y, z, w;
  R.GetQuaternion(x, y, z, w);
  if (w < 0.0) x = -x, y = -y, z = -z, w = -w;
  const double n = std::sqrt(x * x + y * y + z * z);
  const double s = n > 0.0 ? 2.0 * std::atan2(n, w) / n : 2.0;
  return KDL::Vector(s * x, s * y, s * z);
}

/// Worst |core rate - KDL rate| over the states, the whole cycle (FK, pose error, feedback) on
/// KDL's side; the KDL weights and optimum come from the configuration, not from the core.
double worst_kdl_difference(const ControllerConfig& cfg, const std::vector<State>& states) {
  const Controller c = make_controller(cfg);
  const KDL::Chain chain = kdl_chain(cfg.model.chain.dh());
  const Vec7 w = weights_of(cfg), bar = theta_bar_of(cfg);
  KDL::JntArray weights(7), opt(7);
  for (unsigned i = 0; i < 7; ++i) {
    weights(i) = w(static_cast<int>(i));
    opt(i) = bar(static_cast<int>(i));
  }
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainIkSolverVel_pinv_nso nso(chain, opt, weights, 1e-5, 150);
  const double gain = 1.0 / cfg.dt;  // dead-beat feedback (feedback_gain 0)
  double worst = 0.0;
  for (const State& s : states) {
    KDL::JntArray q(7), qdot(7);
    for (unsigned i = 0; i < 7; ++i) q(i) = s.theta(static_cast<int>(i));
    const Mat3& R = s.sample.pose.R;
    const KDL::Frame desired(
        KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1),
                      R(2, 2)),
        KDL::Vector(s.sample.pose.p(0), s.sample.pose.p(1), s.sample.pose.p(2)));
    KDL::Frame f;
    EXPECT_GE(fk.JntToCart(q, f), 0);
    const Twist& td = s.sample.twist;  // ours [omega; v], KDL's [v; omega]
    const KDL::Twist t(
        KDL::Vector(td(3), td(4), td(5)) + gain * (desired.p - f.p),
        KDL::Vector(td(0), td(1), td(2)) + gain * log_map(desired.M * f.M.Inverse()));
    // KDL's null-space term is (1 - J+ J) (-2 alpha g / A) W (q - q_opt) with g = z and
    // A = |W (q - q_opt)|^2; eq. 5's is (1 - J+ J) (-k) W (q - theta_bar): alpha = k A / (2 g).
    double g = 0.0, A = 0.0;
    for (unsigned i = 0; i < 7; ++i) {
      const double d = q(i) - opt(i);
      g += 0.5 * d * d * weights(i);
      A += d * d * weights(i) * weights(i);
    }
    nso.setAlpha(g > 0.0 ? cfg.k_null * A / (2.0 * g) : 0.0);
    EXPECT_GE(nso.CartToJnt(q, t, qdot), 0);
    const CycleResult r = control_cycle(c, s.theta, s.sample);
    EXPECT_EQ(r.status, CycleStatus::ok);
    for (unsigned i = 0; i < 7; ++i)
      worst = std::max(worst, std::abs(r.rate(static_cast<int>(i)) - qdot(i)));
  }
  return worst;
}

TEST(MethodReference, AugmentedRateAgreesWithKdlPinvNsoAlongAWeld) {
  // The benchmark's set-up: mid strategy (theta-bar = theta_R), k = 1, dead-beat feedback.
  const ControllerConfig cfg;
  const std::vector<State> states = weld_states(make_controller(cfg), 300);
  ASSERT_EQ(states.size(), 300u);
  const double worst = worst_kdl_difference(cfg, states);
  std::printf("300 pipe-bride states: max |rate - KDL pinv_nso rate| = %.3g rad/s\n", worst);
  EXPECT_LE(worst, kRateTolerance) << "max |rate - KDL rate| " << worst;
}

TEST(MethodReference, AugmentedRateAgreesWithKdlForAnotherThetaBarAndGain) {
  // Neither k = 1 nor theta_R is special: the paper's theta_Lambda as theta-bar, k = 2.5.
  ControllerConfig cfg;
  cfg.strategy = Strategy::mean;
  cfg.theta_bar << kPi / 2, -kPi / 3, kPi, 0, kPi / 3, 0;
  cfg.k_null = 2.5;
  const std::vector<State> states = weld_states(make_controller(cfg), 200);
  const double worst = worst_kdl_difference(cfg, states);
  EXPECT_LE(worst, kRateTolerance) << "max |rate - KDL rate| " << worst;
}

// ---------------------------------------------------------------------------------------------
// No KDL, no factorisation of J: the self-motion's rate of descent of z.

TEST(MethodReference, SelfMotionDescendsZAtMinusKTimesTheProjectedGradientSquared) {
  // With t = 0 eq. 5 is theta-dot = P h, P = 1 - J^+ J the projector on the null space, so
  // dz/dt = grad z . P (-k grad z) = -k |P grad z|^2. dz/dt is taken by a central difference of
  // z (a quadratic: exact to rounding) along the core's rate; P grad z = n (n . grad z) / |n|^2
  // with n the generalised cross product of J's columns.
  for (const double k : {1.0, 0.3}) {
    ControllerConfig cfg;
    cfg.k_null = k;
    const Controller c = make_controller(cfg);
    const Vec7 w = weights_of(cfg), bar = theta_bar_of(cfg);
    std::vector<Vec7> thetas;
    for (const State& s : weld_states(c, 100)) thetas.push_back(s.theta);
    std::mt19937_64 rng(17);
    for (int i = 0; i < 100; ++i) thetas.push_back(test::random_joints(rng, 2.5));
    int checked = 0;
    for (const Vec7& theta : thetas) {
      const ChainState s = chain_state(cfg.model.chain, theta);
      if (lq_solve<7>(s.J, Vec6::Zero(), 1e-9).rcond < 1e-2) continue;  // off singularities
      ++checked;
      const RateSolution r = resolve_augmented(s.J, Twist::Zero(), theta, c.objective, 1e-9);
      const double eps = 1e-4;
      const double dz_dt =
          (z_of(w, bar, theta + eps * r.rate) - z_of(w, bar, theta - eps * r.rate)) / (2.0 * eps);
      const Vec7 grad = w.cwiseProduct(theta - bar);
      const Vec7 n = null_vector(s.J);
      const double expected = -k * n.dot(grad) * n.dot(grad) / n.squaredNorm();
      EXPECT_NEAR(dz_dt, expected, 1e-9 * (1.0 + std::abs(expected)))
          << "k " << k << " theta " << theta.transpose();
      // And the rate is that projection itself: -k P grad z.
      const Vec7 want = -k * n * (n.dot(grad) / n.squaredNorm());
      EXPECT_LT((r.rate - want).cwiseAbs().maxCoeff(), 1e-9) << theta.transpose();
    }
    EXPECT_GT(checked, 150);
  }
}

TEST(MethodReference, RateIsTheTextbookMinimumNormSolutionPlusTheProjectedH) {
  // A nonzero twist: eq. 5 written out, J^+ = J^T (J J^T)^-1 (rank 6), on the core's Jacobian.
  ControllerConfig cfg;
  cfg.k_null = 1.7;
  const Controller c = make_controller(cfg);
  const Vec7 w = weights_of(cfg), bar = theta_bar_of(cfg);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  int checked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Vec7 theta = test::random_joints(rng, 2.5);
    Twist t;
    for (int i = 0; i < 6; ++i) t(i) = u(rng);
    const ChainState s = chain_state(cfg.model.chain, theta);
    if (lq_solve<7>(s.J, Vec6::Zero(), 1e-9).rcond < 1e-2) continue;
    ++checked;
    const Eigen::Matrix<double, 7, 6> Jp = s.J.transpose() * Mat6(s.J * s.J.transpose()).inverse();
    const Vec7 h = -cfg.k_null * w.cwiseProduct(theta - bar);
    const Vec7 want = Jp * t + (Mat7::Identity() - Jp * s.J) * h;
    const RateSolution r = resolve_augmented(s.J, t, theta, c.objective, 1e-9);
    EXPECT_LT((r.rate - want).cwiseAbs().maxCoeff(), 1e-9) << "trial " << trial;
  }
  EXPECT_GT(checked, 100);
}

// ---------------------------------------------------------------------------------------------
// The six-joint solve: a square system, solved by LU.

TEST(MethodReference, SixJointCycleIsThePlainSixBySixSolveAlongAWeld) {
  ControllerConfig cfg;
  cfg.strategy = Strategy::none;
  const Controller c = make_controller(cfg);
  const std::vector<State> states = weld_states(c, 300);
  ASSERT_EQ(states.size(), 300u);
  double worst = 0.0;
  for (const State& s : states) {
    const CycleResult r = control_cycle(c, s.theta, s.sample);
    const ChainState cs = chain_state(cfg.model.chain, s.theta);
    const Twist t = s.sample.twist + (1.0 / cfg.dt) * pose_error(cs.tool, s.sample.pose);
    const Vec6 x = Mat6(cs.J.leftCols<6>()).fullPivLu().solve(t);
    worst = std::max(worst, (r.rate.head<6>() - x).cwiseAbs().maxCoeff());
    EXPECT_EQ(r.rate(6), 0.0);
    EXPECT_EQ(r.theta_next(6), s.theta(6));  // the virtual joint is held
    EXPECT_TRUE(r.theta_next == Vec7(s.theta + cfg.dt * r.rate));
  }
  std::printf("300 pipe-bride states: max |six-joint rate - LU rate| = %.3g rad/s\n", worst);
  EXPECT_LE(worst, kRateTolerance) << "max |rate - LU rate| " << worst;
}

}  // namespace
}  // namespace arcsym
