// The joint-list chain (a URDF's form) against the DH chain it must equal, finite differences of
// its own FK, and the builders that append the torch and the virtual joint.
#include <gtest/gtest.h>

#include <cstring>
#include <numbers>

#include "arcsym/kinematics/kinematics.hpp"
#include "arcsym/kinematics/path_sample.hpp"
#include "arcsym/kinematics/robot_model.hpp"
#include "test_support.hpp"

namespace arcsym {
namespace {

constexpr double kPi = std::numbers::pi;

bool same_bits(const Pose& x, const Pose& y) {
  return std::memcmp(x.R.data(), y.R.data(), sizeof(double) * 9) == 0 &&
         std::memcmp(x.p.data(), y.p.data(), sizeof(double) * 3) == 0;
}

Pose rpy_pose(double x, double y, double z, double roll, double pitch, double yaw) {
  Pose T;
  T.R = (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
         Eigen::AngleAxisd(roll, Vec3::UnitX()))
            .toRotationMatrix();
  T.p << x, y, z;
  return T;
}

/// A chain with tilted axes, offsets and a tip: nothing lines up, so a transposed rotation, a
/// swapped product or an axis taken in the wrong frame shows in FK or the Jacobian.
JointChain skewed_chain() {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  JointChain::Joints j{};
  for (auto& joint : j) {
    joint.origin = rpy_pose(0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng), u(rng), u(rng), u(rng));
    joint.axis = Vec3(u(rng), u(rng), u(rng)).normalized();
    joint.offset = u(rng);
  }
  return JointChain(j, rpy_pose(0.1, -0.05, 0.2, 0.3, -0.2, 0.1));
}

TEST(JointChain, AxisRotationIsRodrigues) {
  const Vec3 a = Vec3(0.2, -0.7, 0.4).normalized();
  for (double q : {0.0, 0.3, -2.0, kPi}) {
    const Mat3 R = axis_rotation(a, q);
    EXPECT_LT((R - Eigen::AngleAxisd(q, a).toRotationMatrix()).norm(), 1e-15) << q;
  }
}

TEST(JointChain, EqualsTheDhChainItWasConvertedFrom) {
  const RobotModel m = puma560_welding_torch();
  const JointChain j = to_joint_chain(m.chain.dh());
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 1000; ++trial) {
    const Vec7 q = test::random_joints(rng);
    const ChainState a = chain_state(m.chain.dh(), q);
    const ChainState b = chain_state(j, q);
    ASSERT_LT((a.tool.p - b.tool.p).norm(), 1e-14) << trial;
    ASSERT_LT((a.tool.R - b.tool.R).norm(), 1e-14) << trial;
    ASSERT_LT((a.J - b.J).norm(), 1e-14) << trial;
    const Pose fk = forward_kinematics(j, q);
    ASSERT_TRUE(same_bits(fk, b.tool)) << "FK and chain_state of a joint list differ";
  }
}

TEST(JointChain, JacobianMatchesCentralDifferencesOfFk) {
  const JointChain c = skewed_chain();
  std::mt19937_64 rng(11);
  const double h = 1e-6;
  for (int trial = 0; trial < 300; ++trial) {
    const Vec7 q = test::random_joints(rng);
    const ChainState s = chain_state(c, q);
    for (int k = 0; k < 7; ++k) {
      Vec7 qp = q, qm = q;
      qp(k) += h;
      qm(k) -= h;
      const Twist fd = twist_between(forward_kinematics(c, qm), forward_kinematics(c, qp), 2 * h);
      ASSERT_LT((fd - s.J.col(k)).norm(), 1e-8) << "joint " << k + 1 << " trial " << trial;
    }
  }
}

TEST(JointChain, ComposesOriginThenRotationThenTip) {
  // Built factor by factor for one joint set: the order of the products is the definition.
  const JointChain c = skewed_chain();
  const Vec7 q = (Vec7() << 0.1, -0.4, 0.9, 1.3, -2.1, 0.6, 0.2).finished();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 7; ++i) {
    const ChainJoint& j = c.joints()[i];
    Eigen::Isometry3d o = Eigen::Isometry3d::Identity();
    o.linear() = j.origin.R;
    o.translation() = j.origin.p;
    T = T * o * Eigen::AngleAxisd(q(i) + j.offset, j.axis);
  }
  Eigen::Isometry3d tip = Eigen::Isometry3d::Identity();
  tip.linear() = c.tip().R;
  tip.translation() = c.tip().p;
  T = T * tip;
  const Pose fk = forward_kinematics(c, q);
  EXPECT_LT((fk.R - T.linear()).norm(), 1e-14);
  EXPECT_LT((fk.p - T.translation()).norm(), 1e-14);
}

TEST(ChainBuilders, TableOneWithAnAlongZTorchIsTheSameDhChainBitForBit) {
  const RobotModel m = puma560_welding_torch();
  DhRows6 rows{};
  for (int i = 0; i < 6; ++i) rows[i] = m.chain.dh().rows()[i];
  const Chain c = augmented_dh_chain(rows, m.tool);
  ASSERT_EQ(c.kind(), Chain::Kind::dh);
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec7 q = test::random_joints(rng);
    ASSERT_TRUE(same_bits(chain_state(c, q).tool, chain_state(m.chain, q).tool));
  }
}

TEST(ChainBuilders, TiltedTorchOnDhRowsIsFlangeTimesTool) {
  const RobotModel m = puma560_welding_torch();
  DhRows6 rows{};
  for (int i = 0; i < 6; ++i) rows[i] = m.chain.dh().rows()[i];
  const Pose tool = rpy_pose(0.02, -0.01, 0.35, 0.0, 0.4, 0.1);
  const Chain c = augmented_dh_chain(rows, tool);
  ASSERT_EQ(c.kind(), Chain::Kind::joints);
  std::mt19937_64 rng(9);
  for (int trial = 0; trial < 200; ++trial) {
    Vec7 q = test::random_joints(rng);
    q(6) = 0.0;
    const Pose flange = flange_frame(m.chain, m.tool, q.head<6>());
    const Pose tip = forward_kinematics(c, q);
    EXPECT_LT((tip.R - flange.R * tool.R).norm(), 1e-14);
    EXPECT_LT((tip.p - (flange.p + flange.R * tool.p)).norm(), 1e-14);
    // The flange of the joint list is the same frame as the DH table's F_6.
    const Pose f2 = flange_frame(c, tool, q.head<6>());
    EXPECT_LT((f2.R - flange.R).norm(), 1e-14);
    EXPECT_LT((f2.p - flange.p).norm(), 1e-14);
  }
}

TEST(ChainBuilders, VirtualJointTurnsAboutTheElectrodeAxis) {
  // Turning joint 7 leaves the tip point and the tool z axis where they are, for a torch that
  // is not along the flange's z axis.
  const RobotModel m = puma560_welding_torch();
  DhRows6 rows{};
  for (int i = 0; i < 6; ++i) rows[i] = m.chain.dh().rows()[i];
  const Chain c = augmented_dh_chain(rows, rpy_pose(0.05, 0.0, 0.3, 0.0, 0.6, 0.0));
  Vec7 q = (Vec7() << 0.2, -1.0, 1.4, 0.3, 0.5, -0.2, 0.0).finished();
  const Pose a = forward_kinematics(c, q);
  q(6) = 1.1;
  const Pose b = forward_kinematics(c, q);
  EXPECT_LT((a.p - b.p).norm(), 1e-15);
  EXPECT_LT((a.R.col(2) - b.R.col(2)).norm(), 1e-15);
  EXPECT_GT((a.R.col(0) - b.R.col(0)).norm(), 0.5);
}

TEST(ChainBuilders, ModifiedDhOfThePumaEqualsItsStandardDh) {
  // Craig's modified DH table of the Puma 560 (Introduction to Robotics, table 3.4: a2 =
  // 0.4318, a3 = -0.0203, d3 = 0.1491 (Craig's 0.15005 replaced by Table 1's), d4 = 0.4331) and
  // the standard table of the same arm: one frame convention turned into the other must give
  // the same flange pose up to the fixed base and flange frames, which are identical here
  // because both tables put F_0 at joint 1 with z up and end at the wrist centre.
  DhRows6 std_rows{}, mod_rows{};
  //              a        b       alpha            (standard: alpha of the link after)
  std_rows[0] = {0.0, 0.0, -kPi / 2, 0.0};
  std_rows[1] = {0.4318, 0.0, 0.0, 0.0};
  std_rows[2] = {-0.0203, 0.1491, kPi / 2, 0.0};
  std_rows[3] = {0.0, 0.4331, -kPi / 2, 0.0};
  std_rows[4] = {0.0, 0.0, kPi / 2, 0.0};
  std_rows[5] = {0.0, 0.0, 0.0, 0.0};
  // Modified: row i carries a_{i-1}, alpha_{i-1} of the link before joint i, and b_i.
  mod_rows[0] = {0.0, 0.0, 0.0, 0.0};
  for (int i = 1; i < 6; ++i) mod_rows[i] = {std_rows[i - 1].a, 0.0, std_rows[i - 1].alpha, 0.0};
  for (int i = 0; i < 6; ++i) mod_rows[i].b = std_rows[i].b;
  const Chain s = augmented_dh_chain(std_rows, Pose{});
  const Chain m = augmented_modified_dh_chain(mod_rows, Pose{});
  ASSERT_EQ(m.kind(), Chain::Kind::joints);
  std::mt19937_64 rng(13);
  for (int trial = 0; trial < 300; ++trial) {
    const Vec7 q = test::random_joints(rng);
    // The standard table's F_6 follows the last row's Rx(alpha_6) Tx(a_6), zero here, so both
    // end in the frame of joint 6 moved by b_6 along its axis.
    const Pose a = flange_frame(s, Pose{}, q.head<6>());
    const Pose b = flange_frame(m, Pose{}, q.head<6>());
    ASSERT_LT((a.p - b.p).norm(), 1e-14) << trial;
    ASSERT_LT((a.R - b.R).norm(), 1e-14) << trial;
  }
}

}  // namespace
}  // namespace arcsym
