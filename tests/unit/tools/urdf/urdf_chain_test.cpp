// read_urdf_chain on a hand-written arm (fixed joints in the middle and at the end, branches,
// meshes, ros2_control and gazebo blocks, tilted axes, a continuous joint), and one test per
// refusal, each checking that the message names the file and the joint or link at fault.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "arcsym/urdf/urdf_chain.hpp"
#include "test_files.hpp"

namespace arcsym {
namespace {

using cell::UrdfChain;
using test::urdf_data;

/// An <origin>, computed here rather than by urdfdom: translation xyz, then
/// R = Rz(yaw) Ry(pitch) Rx(roll), the URDF convention.
Pose origin(double x, double y, double z, double roll, double pitch, double yaw) {
  Pose T;
  T.R = (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
         Eigen::AngleAxisd(roll, Vec3::UnitX()))
            .toRotationMatrix();
  T.p = Vec3(x, y, z);
  return T;
}

Pose operator*(const Pose& a, const Pose& b) {
  return Pose{a.R * b.R, a.p + a.R * b.p};
}

double max_difference(const Pose& a, const Pose& b) {
  return std::max((a.R - b.R).cwiseAbs().maxCoeff(), (a.p - b.p).cwiseAbs().maxCoeff());
}

constexpr double kHalfPi = 1.5707963267948966;

/// Reads and expects success.
UrdfChain read_ok(const std::string& file, const std::string& base, const std::string& tip) {
  UrdfChain c;
  std::string error;
  EXPECT_TRUE(urdf::read_urdf_chain(file, base, tip, c, error)) << error;
  return c;
}

/// Reads and expects a refusal; returns the message.
std::string refusal(const std::string& file, const std::string& base = "base_link",
                    const std::string& tip = "tool0") {
  UrdfChain c;
  std::string error;
  EXPECT_FALSE(urdf::read_urdf_chain(file, base, tip, c, error));
  EXPECT_EQ(error.rfind(file + ": ", 0), 0u) << "the message starts with the file: " << error;
  return error;
}

TEST(UrdfChain, TestArmJointsInChainOrderWithLimitsAndVelocities) {
  const UrdfChain c = read_ok(urdf_data("test_arm.urdf"), "base_link", "tool0");
  const std::array<std::string, 6> names{"j1", "j2", "j3", "j4", "j5", "j6"};
  EXPECT_EQ(c.names, names);
  // j4 is continuous: no limits of its own, the cell must give them.
  const std::array<bool, 6> has{true, true, true, false, true, true};
  EXPECT_EQ(c.has_limits, has);
  const Vec6 lo = (Vec6() << -2.9, -1.9, -2.5, 0, -2.1, -6.0).finished();
  const Vec6 hi = (Vec6() << 2.9, 1.6, 2.5, 0, 2.1, 6.0).finished();
  const Vec6 vel = (Vec6() << 2.5, 2.0, 2.2, 4.0, 4.5, 6.0).finished();
  for (int i = 0; i < 6; ++i) {
    if (!has[i]) continue;
    EXPECT_EQ(c.limits.min(i), lo(i)) << names[i];
    EXPECT_EQ(c.limits.max(i), hi(i)) << names[i];
  }
  EXPECT_EQ(c.max_velocity, vel);
}

TEST(UrdfChain, TestArmAxesAreNormalisedAndOffsetsZero) {
  const UrdfChain c = read_ok(urdf_data("test_arm.urdf"), "base_link", "tool0");
  const std::array<Vec3, 6> given{Vec3(0.05, 0.02, 1), Vec3(0, 0, 1),   Vec3(0, 0.1, 1),
                                  Vec3(0, 0, 1),       Vec3(0.3, 0, 1), Vec3(0, 0, -1)};
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR((c.joints[i].axis - given[i].normalized()).norm(), 0.0, 1e-15) << c.names[i];
    EXPECT_EQ(c.joints[i].offset, 0.0);
  }
}

TEST(UrdfChain, TestArmFixedJointsFoldIntoTheNextJointAndTheFlange) {
  const UrdfChain c = read_ok(urdf_data("test_arm.urdf"), "base_link", "tool0");
  // The figures of test_arm.urdf, composed here.
  const Pose base_mount = origin(0.05, -0.02, 0.30, 0.02, -0.03, 0.4);
  const Pose j1 = origin(0, 0, 0.12, 0, 0, 0.1);
  const Pose j2 = origin(0.15, 0.08, 0.2, kHalfPi, 0.1, -0.05);
  const Pose extension = origin(0.40, 0, 0, 0, 0, 0.3);
  const Pose j3 = origin(0.05, 0.01, 0.02, 0, 0, -0.3);
  const Pose j4 = origin(0.35, 0, 0.06, 0, kHalfPi, 0);
  const Pose j5 = origin(0, 0, 0.11, -kHalfPi, 0, 0.2);
  const Pose j6 = origin(0, 0.02, 0.09, 0.7, -0.2, 0.1);
  const Pose flange = origin(0, 0, 0.035, 0, 0, 1.2);
  const Pose tool0 = origin(0.001, -0.002, 0.01, 0.3, 0.2, -0.1);
  const std::array<Pose, 6> expected{base_mount * j1, j2, extension * j3, j4, j5, j6};
  for (int i = 0; i < 6; ++i)
    EXPECT_LT(max_difference(c.joints[i].origin, expected[i]), 1e-15) << c.names[i];
  EXPECT_LT(max_difference(c.flange, flange * tool0), 1e-15);
}

TEST(UrdfChain, BaseAndTipMayBeAnyLinksOfThePath) {
  // From the pedestal (not the root) to the flange (not a leaf): base_mount and tool0_joint
  // are outside the chain.
  const UrdfChain c = read_ok(urdf_data("test_arm.urdf"), "pedestal", "flange");
  EXPECT_LT(max_difference(c.joints[0].origin, origin(0, 0, 0.12, 0, 0, 0.1)), 1e-15);
  EXPECT_LT(max_difference(c.flange, origin(0, 0, 0.035, 0, 0, 1.2)), 1e-15);
}

TEST(UrdfChain, SixJointBaseline) {
  const UrdfChain c = read_ok(urdf_data("six_joints.urdf"), "base_link", "tool0");
  EXPECT_EQ(c.names[5], "j6");
  EXPECT_LT(max_difference(c.flange, Pose{}), 1e-15);
}

// --- refusals -----------------------------------------------------------------------------------

TEST(UrdfChainRefuses, AnUnreadableFile) {
  const std::string file = urdf_data("no_such_file.urdf");
  const std::string e = refusal(file);
  EXPECT_NE(e.find("cannot read the file"), std::string::npos) << e;
  EXPECT_NE(e.find("No such file"), std::string::npos) << e;
}

TEST(UrdfChainRefuses, ADirectory) {
  const std::string e = refusal(urdf_data("refused"));
  EXPECT_NE(e.find("cannot read the file (it is a directory)"), std::string::npos) << e;
}

TEST(UrdfChainRefuses, MalformedXml) {
  const std::string e = refusal(urdf_data("refused/truncated.urdf"));
  EXPECT_NE(e.find("not a valid URDF"), std::string::npos) << e;
}

TEST(UrdfChainRefuses, XmlThatIsNoRobot) {
  const std::string e = refusal(urdf_data("refused/not_a_robot.urdf"));
  EXPECT_NE(e.find("not a valid URDF"), std::string::npos) << e;
  EXPECT_NE(e.find("'robot' element"), std::string::npos) << e;
}

TEST(UrdfChainRefuses, ARevoluteJointWithoutLimitWithUrdfdomsReason) {
  const std::string e = refusal(urdf_data("refused/no_limit.urdf"));
  EXPECT_NE(e.find("not a valid URDF"), std::string::npos) << e;
  EXPECT_NE(e.find("[j1]"), std::string::npos) << e;
}

TEST(UrdfChainRefuses, AMissingBaseLink) {
  const std::string e = refusal(urdf_data("six_joints.urdf"), "world", "tool0");
  EXPECT_NE(e.find("no link \"world\" (the base_link)"), std::string::npos) << e;
}

TEST(UrdfChainRefuses, AMissingTipLink) {
  const std::string e = refusal(urdf_data("six_joints.urdf"), "base_link", "flange");
  EXPECT_NE(e.find("no link \"flange\" (the tip_link)"), std::string::npos) << e;
}

TEST(UrdfChainRefuses, ATipAboveTheBase) {
  const std::string e = refusal(urdf_data("six_joints.urdf"), "l3", "l1");
  EXPECT_NE(e.find("link \"l1\" is not below link \"l3\""), std::string::npos) << e;
  EXPECT_NE(e.find("root link \"base_link\""), std::string::npos) << e;
}

TEST(UrdfChainRefuses, ATipOnAnotherBranch) {
  // tool0 and the camera hang off link3 on different branches.
  const std::string e = refusal(urdf_data("test_arm.urdf"), "camera_link", "tool0");
  EXPECT_NE(e.find("link \"tool0\" is not below link \"camera_link\""), std::string::npos) << e;
}

TEST(UrdfChainRefuses, APrismaticJoint) {
  const std::string e = refusal(urdf_data("refused/prismatic.urdf"));
  EXPECT_NE(e.find("joint \"j3\""), std::string::npos) << e;
  EXPECT_NE(e.find("is prismatic"), std::string::npos) << e;
}

TEST(UrdfChainRefuses, APlanarJoint) {
  const std::string e = refusal(urdf_data("refused/planar.urdf"));
  EXPECT_NE(e.find("joint \"j2\""), std::string::npos) << e;
  EXPECT_NE(e.find("is planar"), std::string::npos) << e;
}

TEST(UrdfChainRefuses, AFloatingJoint) {
  const std::string e = refusal(urdf_data("refused/floating.urdf"));
  EXPECT_NE(e.find("joint \"j5\""), std::string::npos) << e;
  EXPECT_NE(e.find("is floating"), std::string::npos) << e;
}

TEST(UrdfChainRefuses, FewerThanSixJointsSayingHowManyAndWhich) {
  const std::string e = refusal(urdf_data("refused/five_joints.urdf"));
  EXPECT_NE(e.find("has 5 revolute/continuous joints (\"j1\", \"j2\", \"j3\", \"j5\", \"j6\"), "
                   "not six"),
            std::string::npos)
      << e;
}

TEST(UrdfChainRefuses, MoreThanSixJointsSayingHowManyAndWhich) {
  const std::string e = refusal(urdf_data("refused/seven_joints.urdf"));
  EXPECT_NE(e.find("has 7 revolute/continuous joints (\"j1\", \"j2\", \"j3\", \"j4\", \"j5\", "
                   "\"j6\", \"j7\"), not six"),
            std::string::npos)
      << e;
}

TEST(UrdfChainRefuses, NoJointsAtAllWhenBaseIsTip) {
  const std::string e = refusal(urdf_data("six_joints.urdf"), "l2", "l2");
  EXPECT_NE(e.find("has 0 revolute/continuous joints, not six"), std::string::npos) << e;
}

TEST(UrdfChainRefuses, AZeroAxis) {
  const std::string e = refusal(urdf_data("refused/zero_axis.urdf"));
  EXPECT_NE(e.find("joint \"j4\" has a zero <axis> (xyz = 0 0 0)"), std::string::npos) << e;
}

TEST(UrdfChainRefuses, AMimicJoint) {
  const std::string e = refusal(urdf_data("refused/mimic.urdf"));
  EXPECT_NE(e.find("joint \"j6\" mimics joint \"j5\""), std::string::npos) << e;
}

TEST(UrdfChainRefuses, ARevoluteJointWithoutMotionRange) {
  const std::string e = refusal(urdf_data("refused/no_range.urdf"));
  EXPECT_NE(e.find("joint \"j2\" is revolute with <limit lower=0 upper=0>"), std::string::npos)
      << e;
}

TEST(UrdfChain, JointsOffThePathDoNotMatter) {
  // test_arm.urdf has a prismatic joint on its second arm; the chain to tool0 never meets it.
  UrdfChain c;
  std::string error;
  EXPECT_TRUE(urdf::read_urdf_chain(urdf_data("test_arm.urdf"), "base_link", "tool0", c, error));
  // Asked for the second arm's carriage, the prismatic joint is in the chain and refused.
  const std::string e = refusal(urdf_data("test_arm.urdf"), "base_link", "aux_carriage");
  EXPECT_NE(e.find("joint \"aux_slide\""), std::string::npos) << e;
}

}  // namespace
}  // namespace arcsym
