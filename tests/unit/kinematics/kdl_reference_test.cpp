// FK and the Jacobian against Orocos KDL built from the same DH table, an independent
// implementation; and the joint-limit mapping from Corke's Puma 560 table to Table 1.
#include <gtest/gtest.h>

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <numbers>

#include "arcsym/kinematics/kinematics.hpp"
#include "arcsym/kinematics/robot_model.hpp"
#include "test_support.hpp"

namespace arcsym {
namespace {

constexpr double kPi = std::numbers::pi;

/// KDL's Frame::DH(a, alpha, d, theta) is standard DH: Rz(theta) Tz(d) Tx(a) Rx(alpha).
KDL::Chain kdl_chain(const DhChain& chain, int joints) {
  KDL::Chain c;
  for (int i = 0; i < joints; ++i) {
    const DhRow& r = chain.rows()[i];
    c.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ),
                              KDL::Frame::DH(r.a, r.alpha, r.b, r.theta_offset)));
  }
  return c;
}

KDL::JntArray to_kdl(const Vec7& q, int n) {
  KDL::JntArray a(n);
  for (int i = 0; i < n; ++i) a(i) = q(i);
  return a;
}

TEST(KdlReference, FkAndJacobianAgreeOnThousandRandomConfigurations) {
  const RobotModel m = puma560_welding_torch();
  const KDL::Chain chain = kdl_chain(m.chain.dh(), 7);
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jac(chain);
  std::mt19937_64 rng(42);
  double worst_p = 0, worst_R = 0, worst_J = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const Vec7 q = test::random_joints(rng);
    const KDL::JntArray qk = to_kdl(q, 7);
    KDL::Frame f;
    ASSERT_GE(fk.JntToCart(qk, f), 0);
    KDL::Jacobian Jk(7);
    ASSERT_GE(jac.JntToJac(qk, Jk), 0);
    const ChainState s = chain_state(m.chain, q);
    for (int r = 0; r < 3; ++r) {
      worst_p = std::max(worst_p, std::abs(s.tool.p(r) - f.p(r)));
      for (int c = 0; c < 3; ++c) worst_R = std::max(worst_R, std::abs(s.tool.R(r, c) - f.M(r, c)));
    }
    // KDL orders a twist [v; omega]; ours is the paper's [omega; pdot].
    for (int c = 0; c < 7; ++c)
      for (int r = 0; r < 3; ++r) {
        worst_J = std::max(worst_J, std::abs(s.J(r, c) - Jk(r + 3, c)));
        worst_J = std::max(worst_J, std::abs(s.J(r + 3, c) - Jk(r, c)));
      }
  }
  EXPECT_LT(worst_p, 1e-12);
  EXPECT_LT(worst_R, 1e-12);
  EXPECT_LT(worst_J, 1e-12);
}

TEST(KdlReference, CorkeLimitsMapToTable1ByTheDocumentedShifts) {
  // Corke's mdl_puma560 structure (alphas +pi/2, 0, -pi/2, pi/2, -pi/2, 0; a3 = +0.0203) with
  // Table 1's lengths, so only the conventions differ. Its wrist centre at q must be Table 1's
  // at theta = (q1, q2 - pi, q3 + pi, q4, q5, q6), seen from a base turned by pi about z.
  const RobotModel m = puma560_welding_torch();
  DhChain::Rows corke_rows = m.chain.dh().rows();
  const double alpha[6] = {kPi / 2, 0, -kPi / 2, kPi / 2, -kPi / 2, 0};
  for (int i = 0; i < 6; ++i) corke_rows[i].alpha = alpha[i];
  corke_rows[2].a = 0.0203;
  const DhChain corke(corke_rows);
  const KDL::Chain wrist_corke = kdl_chain(corke, 4);
  const KDL::Chain wrist_table = kdl_chain(m.chain.dh(), 4);
  KDL::ChainFkSolverPos_recursive fk_c(wrist_corke), fk_t(wrist_table);
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec7 q = test::random_joints(rng);
    Vec7 theta = q;
    theta(1) = q(1) - kPi;
    theta(2) = q(2) + kPi;
    KDL::Frame fc, ft;
    fk_c.JntToCart(to_kdl(q, 4), fc);
    fk_t.JntToCart(to_kdl(theta, 4), ft);
    // Base turned by pi about z: (x, y, z) -> (-x, -y, z).
    EXPECT_NEAR(ft.p.x(), -fc.p.x(), 1e-12);
    EXPECT_NEAR(ft.p.y(), -fc.p.y(), 1e-12);
    EXPECT_NEAR(ft.p.z(), fc.p.z(), 1e-12);
  }
  // The limits follow: Corke q2 in [-45, 225] deg -> theta2 in [-225, 45], q3 [-225, 45] ->
  // theta3 [-45, 225]; and Corke's ready pose maps to the paper's theta_R.
  const JointLimits l = puma560_limits();
  EXPECT_NEAR(l.min(1), -45 * kPi / 180 - kPi, 1e-15);
  EXPECT_NEAR(l.max(1), 225 * kPi / 180 - kPi, 1e-15);
  EXPECT_NEAR(l.min(2), -225 * kPi / 180 + kPi, 1e-15);
  EXPECT_NEAR(l.max(2), 45 * kPi / 180 + kPi, 1e-15);
  EXPECT_NEAR(m.theta_R(1), kPi / 2 - kPi, 1e-15);
  EXPECT_NEAR(m.theta_R(2), -kPi / 2 + kPi, 1e-15);
}

}  // namespace
}  // namespace arcsym
