// The independent oracle for URDF robots: KDL built by kdl_parser from the same URDF file,
// against the core's augmented chain built from read_urdf_chain. Forward kinematics and the 6x7
// Jacobian (torch and virtual joint included) must agree to 1e-12 on 1,000 random
// configurations of each shipped robot and of the hand-written test arm; the Puma's URDF must
// also agree with the core's own Table 1 model; and every shipped cell that names a URDF, loaded
// as the programs load it (load_cell_file with read_urdf_chain), must agree with KDL built from
// its URDF with its torch.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <random>
#include <vector>

#include "arcsym/cell/cell_file.hpp"
#include "arcsym/kinematics/kinematics.hpp"
#include "arcsym/kinematics/robot_model.hpp"
#include "arcsym/urdf/urdf_chain.hpp"
#include "test_files.hpp"

namespace arcsym {
namespace {

constexpr int kTrials = 1000;
constexpr double kTolerance = 1e-12;

/// A torch that is neither along the flange's z axis nor square to it: 22 deg bend about x,
/// some yaw and roll, and an offset tip about 0.38 m out.
Pose bent_torch() {
  Pose t;
  t.R = (Eigen::AngleAxisd(-0.2, Vec3::UnitZ()) * Eigen::AngleAxisd(0.1, Vec3::UnitY()) *
         Eigen::AngleAxisd(22.0 * 3.14159265358979323846 / 180.0, Vec3::UnitX()))
            .toRotationMatrix();
  t.p = Vec3(0.012, -0.141, 0.352);
  return t;
}

KDL::Frame to_kdl(const Pose& p) {
  return KDL::Frame(KDL::Rotation(p.R(0, 0), p.R(0, 1), p.R(0, 2), p.R(1, 0), p.R(1, 1), p.R(1, 2),
                                  p.R(2, 0), p.R(2, 1), p.R(2, 2)),
                    KDL::Vector(p.p(0), p.p(1), p.p(2)));
}

/// KDL's chain from the URDF file itself, then the torch (a fixed segment) and the virtual
/// joint about the electrode axis (a RotZ segment), as the core augments its own.
KDL::Chain kdl_augmented_chain(const std::string& file, const std::string& base,
                               const std::string& tip, const Pose& tool) {
  KDL::Tree tree;
  EXPECT_TRUE(kdl_parser::treeFromFile(file, tree)) << file;
  KDL::Chain chain;
  EXPECT_TRUE(tree.getChain(base, tip, chain)) << file << ": " << base << " to " << tip;
  chain.addSegment(KDL::Segment("torch", KDL::Joint(KDL::Joint::None), to_kdl(tool)));
  chain.addSegment(KDL::Segment("virtual", KDL::Joint(KDL::Joint::RotZ), KDL::Frame::Identity()));
  return chain;
}

struct Errors {
  double p = 0, R = 0, J = 0;
  void take(const Errors& o) {
    p = std::max(p, o.p);
    R = std::max(R, o.R);
    J = std::max(J, o.J);
  }
};

/// Largest differences of FK and Jacobian between `chain` and KDL's `kchain` over kTrials
/// random configurations (robot joints across +-pi, the virtual joint too).
Errors against_kdl(const Chain& chain, const KDL::Chain& kchain, std::uint64_t seed) {
  EXPECT_EQ(kchain.getNrOfJoints(), 7u);
  KDL::ChainFkSolverPos_recursive fk(kchain);
  KDL::ChainJntToJacSolver jac(kchain);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-3.14159265358979, 3.14159265358979);
  Errors e;
  for (int trial = 0; trial < kTrials; ++trial) {
    Vec7 q;
    KDL::JntArray qk(7);
    for (int i = 0; i < 7; ++i) qk(i) = q(i) = u(rng);
    KDL::Frame f;
    KDL::Jacobian Jk(7);
    EXPECT_GE(fk.JntToCart(qk, f), 0);
    EXPECT_GE(jac.JntToJac(qk, Jk), 0);
    const ChainState s = chain_state(chain, q);
    for (int r = 0; r < 3; ++r) {
      e.p = std::max(e.p, std::abs(s.tool.p(r) - f.p(r)));
      for (int c = 0; c < 3; ++c) e.R = std::max(e.R, std::abs(s.tool.R(r, c) - f.M(r, c)));
    }
    // KDL's twist is [v; omega] with the end effector as reference point; ours [omega; pdot].
    for (int c = 0; c < 7; ++c)
      for (int r = 0; r < 3; ++r) {
        e.J = std::max(e.J, std::abs(s.J(r, c) - Jk(r + 3, c)));
        e.J = std::max(e.J, std::abs(s.J(r + 3, c) - Jk(r, c)));
      }
  }
  return e;
}

void report(const std::string& what, const Errors& e) {
  std::printf("[ oracle   ] %-34s max |dp| %.3g m, |dR| %.3g, |dJ| %.3g\n", what.c_str(), e.p, e.R,
              e.J);
  EXPECT_LT(e.p, kTolerance) << what;
  EXPECT_LT(e.R, kTolerance) << what;
  EXPECT_LT(e.J, kTolerance) << what;
}

/// read_urdf_chain + augmented_joint_chain against KDL from the same file.
void check_urdf(const std::string& name, const std::string& base, const std::string& tip,
                const Pose& tool, std::uint64_t seed) {
  const std::string file = name.find('/') == std::string::npos ? test::cell_file(name) : name;
  cell::UrdfChain c;
  std::string error;
  ASSERT_TRUE(urdf::read_urdf_chain(file, base, tip, c, error)) << error;
  const Chain ours = augmented_joint_chain(c.joints, c.flange, tool);
  report(name.substr(name.rfind('/') + 1) + " + torch",
         against_kdl(ours, kdl_augmented_chain(file, base, tip, tool), seed));
}

TEST(KdlOracle, Puma560UrdfAgreesWithKdl) {
  check_urdf("puma560.urdf", "base_link", "flange", bent_torch(), 1);
}

TEST(KdlOracle, Ur5eUrdfAgreesWithKdl) {
  check_urdf("ur5e.urdf", "base_link", "tool0", bent_torch(), 2);
}

TEST(KdlOracle, Irb1600UrdfAgreesWithKdl) {
  check_urdf("irb1600.urdf", "base_link", "tool0", bent_torch(), 3);
}

TEST(KdlOracle, TestArmAgreesWithKdl) {
  check_urdf(test::urdf_data("test_arm.urdf"), "base_link", "tool0", bent_torch(), 4);
}

TEST(KdlOracle, Puma560UrdfIsTable1) {
  // The Puma's URDF with Table 1's electrode frame (0.2 m back along F_6's z) against the core's
  // DH model of Table 1, the paper's robot, and both against KDL from the URDF.
  const RobotModel m = puma560_welding_torch();
  cell::UrdfChain c;
  std::string error;
  const std::string file = test::cell_file("puma560.urdf");
  ASSERT_TRUE(urdf::read_urdf_chain(file, "base_link", "flange", c, error)) << error;
  const Chain from_urdf = augmented_joint_chain(c.joints, c.flange, m.tool);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-3.14159265358979, 3.14159265358979);
  Errors e;
  for (int trial = 0; trial < kTrials; ++trial) {
    Vec7 q;
    for (int i = 0; i < 7; ++i) q(i) = u(rng);
    const ChainState a = chain_state(from_urdf, q);
    const ChainState b = chain_state(m.chain, q);
    e.p = std::max(e.p, (a.tool.p - b.tool.p).cwiseAbs().maxCoeff());
    e.R = std::max(e.R, (a.tool.R - b.tool.R).cwiseAbs().maxCoeff());
    e.J = std::max(e.J, (a.J - b.J).cwiseAbs().maxCoeff());
  }
  report("puma560.urdf vs Table 1 (DH core)", e);
  report("Table 1 (DH core) vs KDL(urdf)",
         against_kdl(m.chain, kdl_augmented_chain(file, "base_link", "flange", m.tool), 6));
  // The URDF's limits are Table 1's (puma560_limits()).
  for (int i = 0; i < 6; ++i) {
    EXPECT_TRUE(c.has_limits[i]);
    EXPECT_NEAR(c.limits.min(i), m.limits.min(i), 1e-15) << "joint " << i + 1;
    EXPECT_NEAR(c.limits.max(i), m.limits.max(i), 1e-15) << "joint " << i + 1;
  }
}

TEST(KdlOracle, ShippedUrdfCellsAgreeWithKdl) {
  // Each cell file naming a URDF, read the way weldpath reads it; its model's chain (robot,
  // torch, virtual joint) against KDL from the URDF the cell names, with the cell's torch.
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(ARCSYM_CELLS_DIR))
    if (entry.path().extension() == ".toml") files.push_back(entry.path());
  std::sort(files.begin(), files.end());  // the same seed for the same cell, run after run
  int checked = 0;
  std::uint64_t seed = 10;
  for (const std::filesystem::path& file : files) {
    const cell::CellResult r = cell::load_cell_file(file.string(), urdf::read_urdf_chain);
    ASSERT_TRUE(r.ok) << r.error;
    if (r.cell.source != cell::ChainSource::urdf) continue;
    const cell::Cell& c = r.cell;
    report(file.filename().string() + " (cell)",
           against_kdl(c.model.chain,
                       kdl_augmented_chain(c.urdf, c.base_link, c.tip_link, c.model.tool), seed++));
    ++checked;
  }
  EXPECT_GE(checked, 2) << "the UR5e and IRB 1600 cells";
}

}  // namespace
}  // namespace arcsym
