#include "eigen_checked.hpp"

#include <Eigen/Householder>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>

#include "arcsym/lq_solver.hpp"

namespace arcsym {

template <int N>
LqSolution<N> lq_solve(const Eigen::Matrix<double, 6, N>& J, const Vec6& t, double pivot_floor) {
  using VecN = Eigen::Matrix<double, N, 1>;
  // J^T = Q R  <=>  J = R^T Q^T = [L 0] Q^T with L = R(0:6, 0:6)^T.
  const Eigen::HouseholderQR<Eigen::Matrix<double, N, 6>> qr(J.transpose());
  const auto& R = qr.matrixQR();  // upper triangle holds R; below it the Householder vectors

  const double rho = std::max(pivot_floor, std::numeric_limits<double>::min());
  const double rho2 = rho * rho;
  LqSolution<N> s;
  VecN y = VecN::Zero();
  double min_pivot = std::numeric_limits<double>::infinity();
  double max_pivot = 0.0;
  // Forward substitution L y = t, with L(i, j) = R(j, i).
  for (int i = 0; i < 6; ++i) {
    double r = t(i);
    for (int j = 0; j < i; ++j) r -= R(j, i) * y(j);
    const double l = R(i, i);
    const double l2 = l * l;
    const double denom = std::max(l2, rho2);  // = l^2 + max(0, rho^2 - l^2)
    y(i) = r * l / denom;
    const double a = std::abs(l);
    min_pivot = std::min(min_pivot, a);
    max_pivot = std::max(max_pivot, a);
  }
  s.damped = min_pivot < rho;
  s.min_pivot = min_pivot;
  s.rcond = max_pivot > 0.0 ? min_pivot / max_pivot : 0.0;

  const auto Q = qr.householderQ();
  s.x = Q * y;
  if constexpr (N > 6) {
    VecN e = VecN::Zero();
    e(N - 1) = 1.0;
    s.null = Q * e;
  } else {
    s.null = VecN::Zero();
  }
  return s;
}

template LqSolution<6> lq_solve<6>(const Eigen::Matrix<double, 6, 6>&, const Vec6&, double);
template LqSolution<7> lq_solve<7>(const Eigen::Matrix<double, 6, 7>&, const Vec6&, double);

}  // namespace arcsym
