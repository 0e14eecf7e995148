// The shipped robot descriptions against the figures their makers publish for the zero pose, and
// the shipped cells that use them: each loads, its torch is the generic one its comments
// describe, its drives' speeds are the URDF's, and its home is inside the limits and away from
// singularities.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "arcsym/cell/cell_file.hpp"
#include "arcsym/kinematics/angles.hpp"
#include "arcsym/kinematics/kinematics.hpp"
#include "arcsym/urdf/urdf_chain.hpp"
#include "test_files.hpp"

namespace arcsym {
namespace {

/// The flange (tip link) of a shipped URDF at joint values theta.
Pose flange_at(const std::string& urdf_file, const Vec6& theta) {
  cell::UrdfChain c;
  std::string error;
  EXPECT_TRUE(urdf::read_urdf_chain(test::cell_file(urdf_file), "base_link", "tool0", c, error))
      << error;
  const Pose none;
  return flange_frame(augmented_joint_chain(c.joints, c.flange, none), none, theta);
}

TEST(ShippedRobots, Ur5eZeroPoseIsUrsDhTable) {
  // UR's table at theta = 0: tool flange at (a2 + a3, -(d4 + d6), d1 - d5), its z axis along
  // the base's -y (alpha1 + alpha4 + alpha5 = pi/2 about x).
  const Pose f = flange_at("ur5e.urdf", Vec6::Zero());
  EXPECT_LT((f.p - Vec3(-0.425 - 0.3922, -(0.1333 + 0.0996), 0.1625 - 0.0997)).norm(), 1e-15);
  const Mat3 R = Eigen::AngleAxisd(90 * kRadPerDeg, Vec3::UnitX()).toRotationMatrix();
  EXPECT_LT((f.R - R).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(ShippedRobots, Irb1600ZeroPoseIsAbbsCalibrationPosition) {
  // ABB: tool0 at (815, 0, 1186.5) mm, orientation (w, x, y, z) = (0.707107, 0, 0.707107, 0).
  const Pose f = flange_at("irb1600.urdf", Vec6::Zero());
  EXPECT_LT((f.p - Vec3(0.815, 0.0, 1.1865)).norm(), 1e-15);
  const Eigen::Quaterniond q(f.R);
  EXPECT_NEAR(std::abs(q.w()), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(q.w() * q.y(), 0.5, 1e-15);
  EXPECT_NEAR(q.x(), 0.0, 1e-15);
  EXPECT_NEAR(q.z(), 0.0, 1e-15);
}

class ShippedCell : public ::testing::TestWithParam<const char*> {};

TEST_P(ShippedCell, LoadsWithTheGenericTorchTheUrdfsSpeedsAndAGoodHome) {
  const std::string file = test::cell_file(GetParam());
  const cell::CellResult r = cell::load_cell_file(file, urdf::read_urdf_chain);
  ASSERT_TRUE(r.ok) << r.error;
  const cell::Cell& c = r.cell;
  EXPECT_EQ(c.source, cell::ChainSource::urdf);

  // The torch: 0.16 m neck bent 22 deg about the flange's x, after a 0.25 m body along its z.
  const Mat3 bend = Eigen::AngleAxisd(22 * kRadPerDeg, Vec3::UnitX()).toRotationMatrix();
  EXPECT_LT((c.model.tool.R - bend).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((c.model.tool.p - (Vec3(0, 0, 0.25) + 0.16 * bend.col(2))).norm(), 1e-15);

  // The drives may do what the maker's URDF says the joints do, no more and no less.
  cell::UrdfChain u;
  std::string error;
  ASSERT_TRUE(urdf::read_urdf_chain(c.urdf, c.base_link, c.tip_link, u, error)) << error;
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(c.drives[i].node_id, i + 1);
    EXPECT_NEAR(c.drives[i].max_velocity, u.max_velocity(i), 1e-12) << c.joint_names[i];
  }

  // Home: 40 deg or more inside every limit, and the robot's Jacobian well conditioned there.
  const Vec6 margins = limit_margins(c.model.limits, c.home);
  EXPECT_GT(margins.minCoeff(), 40 * kRadPerDeg) << margins.transpose() / kRadPerDeg;
  Vec7 q = Vec7::Zero();
  q.head<6>() = c.home;
  const ChainState s = chain_state(c.model.chain, q);
  // Smallest singular value, as the root of J^T J's smallest eigenvalue.
  const Mat6 J = s.J.leftCols<6>();
  const Eigen::SelfAdjointEigenSolver<Mat6> eig(J.transpose() * J);
  const double sigma_min = std::sqrt(std::max(0.0, eig.eigenvalues().minCoeff()));
  EXPECT_GT(sigma_min, 0.15);
}

INSTANTIATE_TEST_SUITE_P(Cells, ShippedCell,
                         ::testing::Values("ur5e-torch.toml", "irb1600-torch.toml"));

}  // namespace
}  // namespace arcsym
