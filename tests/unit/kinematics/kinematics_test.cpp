// Forward kinematics and the geometric Jacobian against finite differences.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <iterator>
#include <limits>
#include <numbers>

#include "arcsym/kinematics/controller.hpp"
#include "arcsym/kinematics/kinematics.hpp"
#include "arcsym/kinematics/path_sample.hpp"
#include "arcsym/kinematics/robot_model.hpp"
#include "test_support.hpp"

namespace arcsym {
namespace {

/// |v - exact| in units in the last place of exact (x87 long double as the reference).
double ulps_from(double v, long double exact) {
  if (exact == 0.0L) return v == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
  const long double ulp = std::ldexp(1.0L, std::ilogb(static_cast<double>(exact)) - 52);
  return static_cast<double>(std::fabs(static_cast<long double>(v) - exact) / ulp);
}

// The core's own sin and cos: within one unit in the last place over the joint range and far
// beyond it, in every quadrant and at its edges (a wrong constant of the range reduction, a
// quadrant's sign, a dropped series term or a dropped correction of r each cost more than that).
TEST(JointSinCos, WithinOneUnitInTheLastPlace) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> joint(-8.0, 8.0), wide(-1e5, 1e5);
  double worst_s = 0.0, worst_c = 0.0;
  auto check = [&](double q) {
    double s = 0.0, c = 0.0;
    joint_sin_cos(q, s, c);
    worst_s = std::max(worst_s, ulps_from(s, std::sin(static_cast<long double>(q))));
    worst_c = std::max(worst_c, ulps_from(c, std::cos(static_cast<long double>(q))));
  };
  for (int i = 0; i < 200000; ++i) check(joint(rng));
  for (int i = 0; i < 20000; ++i) check(wide(rng));
  for (int k = -64; k <= 64; ++k)  // the quadrants' edges and the octants' middles
    for (double f : {-1e-9, 0.0, 1e-9, 0.5}) check((k + f) * (std::numbers::pi / 4));
  EXPECT_LE(worst_s, 1.0);
  EXPECT_LE(worst_c, 1.0);
}

// The small rotations of the cycle (the tracking error, the torch axis's deviation) take the
// core's atan series instead of libm's atan2: the same angle within a unit or two in the last
// place over the whole range the series covers (a wrong coefficient shows near 1e-3 rad), and
// libm's answer beyond it.
TEST(SmallAngles, AxisAngleAndRotationVectorAgreeWithAtan2) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> exponent(-9.0, -2.5), unit(-1.0, 1.0);
  double worst_axis = 0.0, worst_vector = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const double phi = std::pow(10.0, exponent(rng));
    const Vec3 axis = Vec3(unit(rng), unit(rng), unit(rng)).normalized();
    const Mat3 R = axis_rotation(axis, phi);
    // axis_angle: the angle between the two z axes, against atan2 of the same two numbers.
    const Vec3 za = Mat3::Identity().col(2), zb = R.col(2);
    const double want_axis = std::atan2(za.cross(zb).norm(), za.dot(zb));
    worst_axis = std::max(
        worst_axis, std::abs(axis_angle(Mat3::Identity(), R) - want_axis) / (want_axis * 0x1p-52));
    // rotation_vector: s angle / |s| with the angle from atan2, s the skew part.
    const Vec3 sk(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
    const Vec3 want = sk * (std::atan2(sk.norm(), R.trace() - 1.0) / sk.norm());
    worst_vector =
        std::max(worst_vector, (rotation_vector(R) - want).norm() / (want.norm() * 0x1p-52));
  }
  EXPECT_LE(worst_axis, 2.0);
  EXPECT_LE(worst_vector, 4.0);
  // Beyond the series' range: libm's bits.
  const Mat3 big = axis_rotation(Vec3::UnitX(), 0.3);
  EXPECT_EQ(axis_angle(Mat3::Identity(), big),
            std::atan2(Vec3::UnitZ().cross(big.col(2)).norm(), Vec3::UnitZ().dot(big.col(2))));
}

TEST(JointSinCos, ExactPointsFarAnglesAndNonFiniteInput) {
  double s = 1.0, c = 0.0;
  joint_sin_cos(0.0, s, c);
  EXPECT_EQ(s, 0.0);
  EXPECT_EQ(c, 1.0);
  // Beyond 10^5 rad the reduction hands over to libm: the same bits as std::sin/std::cos.
  for (double q : {1e5 + 0.5, -3e7, 1e300}) {
    joint_sin_cos(q, s, c);
    EXPECT_EQ(s, std::sin(q)) << q;
    EXPECT_EQ(c, std::cos(q)) << q;
  }
  for (double q :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    joint_sin_cos(q, s, c);
    EXPECT_TRUE(std::isnan(s) && std::isnan(c)) << q;
  }
}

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

bool same_bits(const Pose& x, const Pose& y) {
  return std::memcmp(x.R.data(), y.R.data(), sizeof(double) * 9) == 0 &&
         std::memcmp(x.p.data(), y.p.data(), sizeof(double) * 3) == 0;
}

/// Forward kinematics as the core computed it before the chain cached cos/sin of its twists.
Pose fk_from_rows(const DhChain& chain, const Vec7& theta) {
  Pose T;
  for (int i = 0; i < kChainJoints; ++i) {
    const Pose A = dh_transform(chain.rows()[i], theta(i));
    T.p += T.R * A.p;
    T.R = T.R * A.R;
  }
  return T;
}

TEST(Kinematics, ChainTransformGivesTheBitsOfDhTransformOfItsRow) {
  // Table 1, and a chain with arbitrary twists and offsets: the cached cos/sin of alpha must
  // give exactly what dh_transform computes from the row, and FK exactly the old bits.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  DhChain::Rows random_rows;
  for (DhRow& r : random_rows) r = {u(rng), u(rng), u(rng), u(rng)};
  const DhChain chains[] = {puma560_welding_torch().chain.dh(), DhChain(random_rows), DhChain()};
  for (const DhChain& chain : chains) {
    for (int trial = 0; trial < 2000; ++trial) {
      const Vec7 q = test::random_joints(rng, 4.0);
      for (int i = 0; i < kChainJoints; ++i)
        ASSERT_TRUE(same_bits(chain.transform(i, q(i)), dh_transform(chain.rows()[i], q(i))))
            << "row " << i + 1 << " trial " << trial;
      // The DH step leaves out products by a row's exact zeros and ones, which can change only
      // the sign of a result that is exactly zero. Table 1 and the random rows have no such
      // results, so they must give the old bits; the all-zero chain makes exact zeros
      // everywhere, so there the values must be equal (-0 == +0) and only zeros may differ.
      const bool zero_chain = &chain == &*std::prev(std::end(chains));
      const Pose old = fk_from_rows(chain, q);
      for (const Pose& now : {forward_kinematics(chain, q), chain_state(chain, q).tool}) {
        if (zero_chain)
          ASSERT_TRUE(now.R == old.R && now.p == old.p) << "trial " << trial;
        else
          ASSERT_TRUE(same_bits(now, old)) << "trial " << trial;
      }
    }
  }
}

TEST(Kinematics, ChainBuiltFromEditedRowsUsesTheirTwists) {
  // Rows are edited on a copy and a new chain is built from it: its cached twists are the new
  // rows', never the old chain's.
  const DhChain table = puma560_welding_torch().chain.dh();
  DhChain::Rows rows = table.rows();
  rows[5].alpha = -rows[5].alpha;
  rows[6].alpha = 0.25;
  const DhChain edited(rows);
  EXPECT_EQ(edited.rows()[5].alpha, rows[5].alpha);
  for (int i : {5, 6}) {
    EXPECT_TRUE(same_bits(edited.transform(i, 0.3), dh_transform(rows[i], 0.3)));
    EXPECT_FALSE(same_bits(edited.transform(i, 0.3), table.transform(i, 0.3)));
  }
  EXPECT_TRUE(same_bits(table.transform(5, 0.3), dh_transform(table.rows()[5], 0.3)));
}

TEST(Kinematics, TipIsTwoTenthsBelowF6AlongTheElectrodeAxis) {
  // Row 7 has b = -0.2 and alpha = 0: F_7 shares z with F_6 and sits 0.2 m back along it,
  // so z_7 points from the tip to the torch holder (the paper's q).
  const RobotModel m = puma560_welding_torch();
  std::mt19937_64 rng(2);
  for (int trial = 0; trial < 100; ++trial) {
    Vec7 q = test::random_joints(rng);
    const Pose tip = forward_kinematics(m.chain, q);
    DhChain::Rows rows = m.chain.dh().rows();
    rows[6] = DhRow{};
    const DhChain six(rows);
    const Pose f6 = forward_kinematics(six, q);
    EXPECT_LT((tip.p - (f6.p - 0.2 * f6.R.col(2))).norm(), 1e-14);
    EXPECT_LT((tip.R.col(2) - f6.R.col(2)).norm(), 1e-14);
  }
}

}  // namespace
}  // namespace arcsym
