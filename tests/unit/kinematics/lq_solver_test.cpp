// The Householder LQ solve against Eigen's CompleteOrthogonalDecomposition and against the exact
// minimum-norm solution of matrices with a known condition number.
#include <gtest/gtest.h>

#include <Eigen/QR>
#include <Eigen/SVD>
#include <cmath>

#include "arcsym/kinematics/lq_solver.hpp"
#include "test_support.hpp"

namespace arcsym {
namespace {

/// Random orthogonal matrix from the QR of a random one.
template <int N>
Eigen::Matrix<double, N, N> random_orthogonal(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  Eigen::Matrix<double, N, N> A;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) A(i, j) = g(rng);
  return Eigen::HouseholderQR<Eigen::Matrix<double, N, N>>(A).householderQ();
}

TEST(LqSolver, MatchesCompleteOrthogonalDecompositionOnRandomJacobians) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 500; ++trial) {
    Mat6x7 J;
    Vec6 t;
    for (int i = 0; i < 6; ++i) {
      t(i) = g(rng);
      for (int j = 0; j < 7; ++j) J(i, j) = g(rng);
    }
    const LqSolution<7> s = lq_solve<7>(J, t, 1e-14);
    const Vec7 ref = Eigen::CompleteOrthogonalDecomposition<Mat6x7>(J).solve(t);
    EXPECT_LT((s.x - ref).norm(), 1e-11 * ref.norm());
    EXPECT_LT((J * s.null).norm(), 1e-13);
    EXPECT_NEAR(s.null.norm(), 1.0, 1e-14);
    EXPECT_LT(std::abs(s.null.dot(s.x)), 1e-12 * s.x.norm());  // minimum norm: x is in row space
    EXPECT_FALSE(s.damped);
  }
}

TEST(LqSolver, ErrorGrowsWithConditionNumberNotItsSquare) {
  // J = U diag(sigma) V^T with sigma from 1 down to 1/kappa: the exact minimum-norm solution is
  // V diag(1/sigma) U^T t, each factor orthogonal, so it is known to a few ulps.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g;
  const double eps = std::numeric_limits<double>::epsilon();
  for (double kappa = 1.0; kappa <= 1e10 * 1.0001; kappa *= 10.0) {
    double worst_lq = 0.0, worst_cod = 0.0, worst_normal = 0.0;
    for (int trial = 0; trial < 20; ++trial) {
      const Mat6 U = random_orthogonal<6>(rng);
      const Mat7 V = random_orthogonal<7>(rng);
      Vec6 sigma;
      for (int i = 0; i < 6; ++i) sigma(i) = std::pow(kappa, -i / 5.0);
      Mat6x7 S = Mat6x7::Zero();
      S.leftCols<6>().diagonal() = sigma;
      const Mat6x7 J = U * S * V.transpose();
      Vec6 t;
      for (int i = 0; i < 6; ++i) t(i) = g(rng);
      Vec7 y = Vec7::Zero();
      y.head<6>() = (U.transpose() * t).cwiseQuotient(sigma);
      const Vec7 exact = V * y;
      const double scale = exact.norm();

      const LqSolution<7> s = lq_solve<7>(J, t, 1e-300);
      worst_lq = std::max(worst_lq, (s.x - exact).norm() / scale);
      const Vec7 cod = Eigen::CompleteOrthogonalDecomposition<Mat6x7>(J).solve(t);
      worst_cod = std::max(worst_cod, (cod - exact).norm() / scale);
      // The textbook J^T (J J^T)^-1 t squares the condition number.
      const Vec7 normal = J.transpose() * (J * J.transpose()).ldlt().solve(t);
      worst_normal = std::max(worst_normal, (normal - exact).norm() / scale);
      EXPECT_LT((J * s.null).norm(), 1e-14) << "kappa " << kappa;
    }
    // Backward-stable solves: relative error O(kappa eps). 100 kappa eps is far below
    // kappa^2 eps as soon as kappa > 100.
    EXPECT_LT(worst_lq, 100.0 * kappa * eps) << "kappa " << kappa;
    EXPECT_LT(worst_lq, 10.0 * std::max(worst_cod, 10 * eps)) << "kappa " << kappa;
    if (kappa >= 1e6) {
      EXPECT_GT(worst_normal, 1e3 * worst_lq) << "kappa " << kappa;
    }
  }
}

TEST(LqSolver, APivotBelowTheFloorIsDampedThoughNotZero) {
  // A nearly singular matrix: its last pivot 1e-9, under the 1e-6 floor but not 0. The solve is
  // damped there (and says so), which bounds the rate; just above the floor it is exact.
  Mat6x7 J = Mat6x7::Zero();
  J.topLeftCorner<6, 6>().setIdentity();
  J(5, 5) = 1e-9;
  const Vec6 t = Vec6::Ones();
  const LqSolution<7> near = lq_solve<7>(J, t, 1e-6);
  EXPECT_TRUE(near.damped);
  EXPECT_LT(near.x.cwiseAbs().maxCoeff(), 1e3);  // undamped: 1e9 on that joint
  J(5, 5) = 2e-6;
  const LqSolution<7> above = lq_solve<7>(J, t, 1e-6);
  EXPECT_FALSE(above.damped);
  EXPECT_LT((J * above.x - t).norm(), 1e-9);
}

TEST(LqSolver, APivotExactlyAtTheFloorIsSolvedExactlyAndNotDamped) {
  // The floor bounds the pivot from below: one exactly at it leaves the solve unchanged
  // (l^2 = rho^2), so the solution is exact and not reported damped; one ulp under it is damped.
  Mat6x7 J = Mat6x7::Zero();
  J.topLeftCorner<6, 6>().setIdentity();
  J(5, 5) = 1e-6;
  const Vec6 t = Vec6::Ones();
  const LqSolution<7> at = lq_solve<7>(J, t, 1e-6);
  ASSERT_EQ(at.min_pivot, 1e-6);  // the pivot is the entry, to the bit
  EXPECT_FALSE(at.damped);
  EXPECT_LT((J * at.x - t).norm(), 1e-9);
  J(5, 5) = std::nextafter(1e-6, 0.0);
  const LqSolution<7> under = lq_solve<7>(J, t, 1e-6);
  EXPECT_TRUE(under.damped);
}

TEST(LqSolver, SingularMatrixIsDampedNeverDividedByZero) {
  Mat6x7 J = Mat6x7::Zero();
  J.topLeftCorner<5, 5>().setIdentity();  // rank 5: row 6 is zero
  Vec6 t = Vec6::Ones();
  const LqSolution<7> s = lq_solve<7>(J, t, 1e-6);
  EXPECT_TRUE(s.x.allFinite());
  EXPECT_TRUE(s.damped);
  EXPECT_EQ(s.rcond, 0.0);
  EXPECT_LT((J * s.x - t).head<5>().norm(), 1e-12);  // the solvable rows are still solved
  const LqSolution<7> zero = lq_solve<7>(Mat6x7::Zero(), t, 1e-6);
  EXPECT_TRUE(zero.x.allFinite());
  EXPECT_TRUE(zero.null.allFinite());
}

TEST(LqSolver, SquareSolveIsTheInverse) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g;
  Mat6 J;
  Vec6 t;
  for (int i = 0; i < 6; ++i) {
    t(i) = g(rng);
    for (int j = 0; j < 6; ++j) J(i, j) = g(rng);
  }
  const LqSolution<6> s = lq_solve<6>(J, t, 1e-14);
  EXPECT_LT((J * s.x - t).norm(), 1e-12);
  EXPECT_EQ(s.null.norm(), 0.0);
}

}  // namespace
}  // namespace arcsym
