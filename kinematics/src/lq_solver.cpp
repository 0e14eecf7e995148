#include "eigen_checked.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "arcsym/kinematics/lq_solver.hpp"

namespace arcsym {

namespace {

// One sweep of six reflections, every loop bound a compile-time constant (the reflection index K
// is a template parameter), so the compiler unrolls the whole solve into straight-line code and
// can overlap the independent dot products of different rows. The arithmetic is that of the
// textbook loop it replaced, operation for operation and in the same order (the sums start from
// 0.0 as before, which matters for the sign of an exact zero), so the results are the same bits.
// One thing is left out: after reflection K, row K's entries right of the diagonal are zero in
// exact arithmetic and nothing reads them (the forward substitution uses L = the lower triangle
// only), so they are not updated; the diagonal entry, which is l_KK, is.

template <int N>
struct Sweep {
  double a[6][N];  // J, row-major, reduced in place to [L 0]
  double v[6][N];  // v[K][j], j >= K: reflector K (H_K = 1 - beta_K v v^T)
  double beta[6];
};

template <int N, int K>
inline void reflect(Sweep<N>& s) {
  double(&a)[6][N] = s.a;
  double(&v)[N] = s.v[K];
  // Reflect row K's tail a(K, K..N-1) onto alpha e_K: v = x - alpha e_K, alpha = -sign(x_K)|x|.
  double norm2 = 0.0;
#pragma GCC unroll 8
  for (int j = K; j < N; ++j) norm2 += a[K][j] * a[K][j];
  const double norm = std::sqrt(norm2);
  const double x0 = a[K][K];
  const double alpha = x0 >= 0.0 ? -norm : norm;
#pragma GCC unroll 8
  for (int j = K; j < N; ++j) v[j] = a[K][j];
  v[K] = x0 - alpha;
  // v^T v = 2 |x| (|x| + |x_K|); a zero row needs no reflection (beta = 0), never 1/0.
  const double vtv = 2.0 * norm * (norm + std::abs(x0));
  const double beta = vtv > 0.0 ? 2.0 / vtv : 0.0;
  s.beta[K] = beta;
  // Rows K..5 times H_K from the right (row K: its diagonal only, see above).
#pragma GCC unroll 8
  for (int i = K; i < 6; ++i) {
    double d = 0.0;
#pragma GCC unroll 8
    for (int j = K; j < N; ++j) d += a[i][j] * v[j];
    d *= beta;
    if (i == K) {
      a[K][K] -= d * v[K];
      continue;
    }
#pragma GCC unroll 8
    for (int j = K; j < N; ++j) a[i][j] -= d * v[j];
  }
}

/// u <- H_K u
template <int N, int K>
inline void apply(const Sweep<N>& s, double (&u)[N]) {
  double d = 0.0;
#pragma GCC unroll 8
  for (int j = K; j < N; ++j) d += s.v[K][j] * u[j];
  d *= s.beta[K];
#pragma GCC unroll 8
  for (int j = K; j < N; ++j) u[j] -= d * s.v[K][j];
}

template <int N, int... K>
inline void sweep(Sweep<N>& s, std::integer_sequence<int, K...>) {
  (reflect<N, K>(s), ...);
}

/// x <- Q x and, for N > 6, n <- Q n: Q = H_0 ... H_5 applied last reflection first, the two
/// vectors side by side (independent chains the processor can overlap).
template <int N, int... K>
inline void apply_q(const Sweep<N>& s, double (&x)[N], double (&n)[N],
                    std::integer_sequence<int, K...>) {
  ((apply<N, 5 - K>(s, x), N > 6 ? apply<N, 5 - K>(s, n) : void()), ...);
}

}  // namespace

template <int N>
LqSolution<N> lq_solve(const Eigen::Matrix<double, 6, N>& J, const Vec6& t, double pivot_floor) {
  Sweep<N> h;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < N; ++j) h.a[i][j] = J(i, j);
  sweep(h, std::make_integer_sequence<int, 6>{});

  const double rho = std::max(pivot_floor, std::numeric_limits<double>::min());
  const double rho2 = rho * rho;
  LqSolution<N> s;
  double y[N] = {};
  double min_pivot = std::numeric_limits<double>::infinity();
  double max_pivot = 0.0;
  // Forward substitution L y = t with L = a(0..5, 0..5), lower-triangular after the reflections.
#pragma GCC unroll 6
  for (int i = 0; i < 6; ++i) {
    double r = t(i);
#pragma GCC unroll 6
    for (int j = 0; j < i; ++j) r -= h.a[i][j] * y[j];
    const double l = h.a[i][i];
    const double denom = std::max(l * l, rho2);  // = l^2 + max(0, rho^2 - l^2) >= rho^2 > 0
    y[i] = r * l / denom;
    const double a = std::abs(l);
    min_pivot = std::min(min_pivot, a);
    max_pivot = std::max(max_pivot, a);
  }
  s.damped = min_pivot < rho;
  s.min_pivot = min_pivot;
  s.rcond = max_pivot > 0.0 ? min_pivot / max_pivot : 0.0;

  double n[N] = {};
  n[N - 1] = N > 6 ? 1.0 : 0.0;
  apply_q(h, y, n, std::make_integer_sequence<int, 6>{});
  for (int j = 0; j < N; ++j) {
    s.x(j) = y[j];
    s.null(j) = N > 6 ? n[j] : 0.0;
  }
  return s;
}

template LqSolution<6> lq_solve<6>(const Eigen::Matrix<double, 6, 6>&, const Vec6&, double);
template LqSolution<7> lq_solve<7>(const Eigen::Matrix<double, 6, 7>&, const Vec6&, double);

}  // namespace arcsym
