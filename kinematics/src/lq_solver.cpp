#include "eigen_checked.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "arcsym/lq_solver.hpp"

namespace arcsym {

namespace {

/// Reflections H_k = 1 - beta_k v_k v_k^T acting on entries k..N-1 (v_k(k..N-1) stored).
template <int N>
struct Reflectors {
  Eigen::Matrix<double, N, 6> v = Eigen::Matrix<double, N, 6>::Zero();
  Eigen::Matrix<double, 6, 1> beta = Eigen::Matrix<double, 6, 1>::Zero();

  /// u <- H_k u
  void apply(int k, Eigen::Matrix<double, N, 1>& u) const {
    double d = 0.0;
    for (int j = k; j < N; ++j) d += v(j, k) * u(j);
    d *= beta(k);
    for (int j = k; j < N; ++j) u(j) -= d * v(j, k);
  }

  /// u <- Q u = H_0 H_1 ... H_5 u
  void apply_q(Eigen::Matrix<double, N, 1>& u) const {
    for (int k = 5; k >= 0; --k) apply(k, u);
  }
};

}  // namespace

template <int N>
LqSolution<N> lq_solve(const Eigen::Matrix<double, 6, N>& J, const Vec6& t, double pivot_floor) {
  using VecN = Eigen::Matrix<double, N, 1>;
  Eigen::Matrix<double, 6, N> A = J;
  Reflectors<N> h;
  for (int k = 0; k < 6; ++k) {
    // Reflect row k's tail A(k, k..N-1) onto alpha e_k: v = x - alpha e_k, alpha = -sign(x_k)|x|.
    double norm2 = 0.0;
    for (int j = k; j < N; ++j) norm2 += A(k, j) * A(k, j);
    const double norm = std::sqrt(norm2);
    const double x0 = A(k, k);
    const double alpha = x0 >= 0.0 ? -norm : norm;
    for (int j = k; j < N; ++j) h.v(j, k) = A(k, j);
    h.v(k, k) = x0 - alpha;
    // v^T v = 2 |x| (|x| + |x_k|); a zero row needs no reflection (beta = 0), never 1/0.
    const double vtv = 2.0 * norm * (norm + std::abs(x0));
    h.beta(k) = vtv > 0.0 ? 2.0 / vtv : 0.0;
    // Rows k..5 times H_k from the right.
    for (int i = k; i < 6; ++i) {
      double d = 0.0;
      for (int j = k; j < N; ++j) d += A(i, j) * h.v(j, k);
      d *= h.beta(k);
      for (int j = k; j < N; ++j) A(i, j) -= d * h.v(j, k);
    }
  }

  const double rho = std::max(pivot_floor, std::numeric_limits<double>::min());
  const double rho2 = rho * rho;
  LqSolution<N> s;
  VecN y = VecN::Zero();
  double min_pivot = std::numeric_limits<double>::infinity();
  double max_pivot = 0.0;
  // Forward substitution L y = t with L = A(0..5, 0..5), lower-triangular after the reflections.
  for (int i = 0; i < 6; ++i) {
    double r = t(i);
    for (int j = 0; j < i; ++j) r -= A(i, j) * y(j);
    const double l = A(i, i);
    const double denom = std::max(l * l, rho2);  // = l^2 + max(0, rho^2 - l^2) >= rho^2 > 0
    y(i) = r * l / denom;
    const double a = std::abs(l);
    min_pivot = std::min(min_pivot, a);
    max_pivot = std::max(max_pivot, a);
  }
  s.damped = min_pivot < rho;
  s.min_pivot = min_pivot;
  s.rcond = max_pivot > 0.0 ? min_pivot / max_pivot : 0.0;

  s.x = y;
  h.apply_q(s.x);
  s.null = VecN::Zero();
  if constexpr (N > 6) {
    s.null(N - 1) = 1.0;
    h.apply_q(s.null);
  }
  return s;
}

template LqSolution<6> lq_solve<6>(const Eigen::Matrix<double, 6, 6>&, const Vec6&, double);
template LqSolution<7> lq_solve<7>(const Eigen::Matrix<double, 6, 7>&, const Vec6&, double);

}  // namespace arcsym
