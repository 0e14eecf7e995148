// Forward kinematics and the geometric Jacobian against finite differences.
#include <gtest/gtest.h>

#include "arcsym/kinematics.hpp"
#include "arcsym/path_sample.hpp"
#include "arcsym/robot_model.hpp"
#include "test_support.hpp"

namespace arcsym {
namespace {

TEST(Kinematics, JacobianMatchesCentralDifferencesOfFk) {
  const RobotModel m = puma560_welding_torch();
  std::mt19937_64 rng(1);
  const double h = 1e-6;
  for (int trial = 0; trial < 1000; ++trial) {
    const Vec7 q = test::random_joints(rng);
    const ChainState s = chain_state(m.chain, q);
    const Pose fk = forward_kinematics(m.chain, q);
    ASSERT_LT((fk.p - s.tool.p).norm(), 1e-15);
    ASSERT_LT((fk.R - s.tool.R).norm(), 1e-15);
    for (int j = 0; j < 7; ++j) {
      Vec7 qp = q, qm = q;
      qp(j) += h;
      qm(j) -= h;
      const Pose a = forward_kinematics(m.chain, qm), b = forward_kinematics(m.chain, qp);
      const Twist fd = twist_between(a, b, 2 * h);
      // Central differences are O(h^2) accurate: ~1e-12 with lengths of order 1.
      EXPECT_LT((fd - s.J.col(j)).norm(), 1e-8) << "joint " << j + 1 << " trial " << trial;
    }
  }
}

TEST(Kinematics, DhTransformIsARotationAndMatchesDefinition) {
  const DhRow row{0.3, -0.2, 0.7, 0.1};
  const Pose T = dh_transform(row, 0.4);
  EXPECT_LT((T.R * T.R.transpose() - Mat3::Identity()).norm(), 1e-15);
  EXPECT_NEAR(T.R.determinant(), 1.0, 1e-15);
  // Rz(theta) Tz(b) Tx(a) Rx(alpha) built factor by factor.
  const double q = 0.5;
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(q, Vec3::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d Rx = Eigen::AngleAxisd(row.alpha, Vec3::UnitX()).toRotationMatrix();
  EXPECT_LT((T.R - Rz * Rx).norm(), 1e-15);
  EXPECT_LT((T.p - (Vec3(0, 0, row.b) + Rz * Vec3(row.a, 0, 0))).norm(), 1e-15);
}

TEST(Kinematics, TipIsTwoTenthsBelowF6AlongTheElectrodeAxis) {
  // Row 7 has b = -0.2 and alpha = 0: F_7 shares z with F_6 and sits 0.2 m back along it,
  // so z_7 points from the tip to the torch holder (the paper's q).
  const RobotModel m = puma560_welding_torch();
  std::mt19937_64 rng(2);
  for (int trial = 0; trial < 100; ++trial) {
    Vec7 q = test::random_joints(rng);
    const Pose tip = forward_kinematics(m.chain, q);
    DhChain six = m.chain;
    six.rows[6] = DhRow{};
    const Pose f6 = forward_kinematics(six, q);
    EXPECT_LT((tip.p - (f6.p - 0.2 * f6.R.col(2))).norm(), 1e-14);
    EXPECT_LT((tip.R.col(2) - f6.R.col(2)).norm(), 1e-14);
  }
}

}  // namespace
}  // namespace arcsym
