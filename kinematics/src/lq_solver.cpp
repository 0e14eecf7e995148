#include "eigen_checked.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "arcsym/kinematics/lq_solver.hpp"
#include "pair.hpp"

namespace arcsym {

namespace {

// One sweep of six reflections, every loop bound a compile-time constant (the reflection index K
// is a template parameter), so the compiler unrolls the whole solve into straight-line code.
// The matrix is held by columns, each column as three pairs of rows (rows 2p and 2p+1 in one
// SSE2 register, see pair.hpp), so one instruction updates two rows: the reflections
// act on rows independently, and each lane does its row's operations in the textbook order
// (every sum starts from 0.0 and adds term j = K, K+1, ... in turn, which also decides the sign
// of an exact zero). The results are therefore the bits of the scalar loop this replaced; the
// benchmark's agreement check and the trajectory checksums in the tests hold it to that.
// Pairing costs some work nobody reads: after reflection K, row K's entries right of the
// diagonal are zero in exact arithmetic and the forward substitution reads only the lower
// triangle, so whatever a later reflection leaves there in the other lane of a pair is never
// used; the diagonal entry, which is l_KK, is updated as before.

using detail::Pair;  // here rows 2p (lane 0) and 2p+1 (lane 1), or the vectors x and n

template <int N>
struct Sweep {
  Pair a[N][3];    // a[j][p]: J's column j, rows 2p and 2p+1, reduced in place to [L 0]
  double v[6][N];  // v[K][j], j >= K: reflector K (H_K = 1 - beta_K v v^T)
  double beta[6];
};

template <int N, int K>
inline void reflect(Sweep<N>& s) {
  double(&v)[N] = s.v[K];
  // Reflect row K's tail a(K, K..N-1) onto alpha e_K: v = x - alpha e_K, alpha = -sign(x_K)|x|.
  double norm2 = 0.0;
#pragma GCC unroll 8
  for (int j = K; j < N; ++j) norm2 += s.a[j][K / 2][K % 2] * s.a[j][K / 2][K % 2];
  const double norm = std::sqrt(norm2);
  const double x0 = s.a[K][K / 2][K % 2];
  const double alpha = x0 >= 0.0 ? -norm : norm;
#pragma GCC unroll 8
  for (int j = K; j < N; ++j) v[j] = s.a[j][K / 2][K % 2];
  v[K] = x0 - alpha;
  // v^T v = 2 |x| (|x| + |x_K|); a zero row needs no reflection (beta = 0), never 1/0.
  const double vtv = 2.0 * norm * (norm + std::abs(x0));
  const double beta = vtv > 0.0 ? 2.0 / vtv : 0.0;
  s.beta[K] = beta;
  // Rows K..5 times H_K from the right, two rows at a time: the pairs from the one holding row K.
  // Row K needs only its diagonal (see above); its pair partner below K is done and unread.
#pragma GCC unroll 3
  for (int p = K / 2; p < 3; ++p) {
    Pair d = {0.0, 0.0};
#pragma GCC unroll 8
    for (int j = K; j < N; ++j) d += s.a[j][p] * v[j];
    d *= beta;
#pragma GCC unroll 8
    for (int j = K; j < N; ++j) s.a[j][p] -= d * v[j];
  }
}

/// (x, n) <- H_K (x, n): both vectors in one pair, x in lane 0 and n in lane 1.
template <int N, int K>
inline void apply(const Sweep<N>& s, Pair (&u)[N]) {
  Pair d = {0.0, 0.0};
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

/// x <- Q x and n <- Q n: Q = H_0 ... H_5 applied last reflection first.
template <int N, int... K>
inline void apply_q(const Sweep<N>& s, Pair (&u)[N], std::integer_sequence<int, K...>) {
  (apply<N, 5 - K>(s, u), ...);
}

}  // namespace

template <int N>
LqSolution<N> lq_solve(const Eigen::Matrix<double, 6, N>& J, const Vec6& t, double pivot_floor) {
  // J taken a pair of rows at a time (chain_state() stores its columns so), not by memcpy: GCC
  // makes the 336-byte copy a `rep movsq`, whose start-up and stores sat on the critical path.
  Sweep<N> h;
#pragma GCC unroll 8
  for (int j = 0; j < N; ++j)
#pragma GCC unroll 3
    for (int p = 0; p < 3; ++p) h.a[j][p] = Pair{J(2 * p, j), J(2 * p + 1, j)};
  sweep(h, std::make_integer_sequence<int, 6>{});

  const double rho = std::max(pivot_floor, std::numeric_limits<double>::min());
  const double rho2 = rho * rho;
  LqSolution<N> s;
  // lane 0: y, then x; lane 1: e_N, then the null-space direction. Each entry is set whole below
  // (a zero-initialised array becomes a `rep stosq` on the critical path, as the copy above).
  Pair u[N];
  double min_pivot = std::numeric_limits<double>::infinity();
  double max_pivot = 0.0;
  // Forward substitution L y = t with L = a(0..5, 0..5), lower-triangular after the reflections.
#pragma GCC unroll 6
  for (int i = 0; i < 6; ++i) {
    double r = t(i);
#pragma GCC unroll 6
    for (int j = 0; j < i; ++j) r -= h.a[j][i / 2][i % 2] * u[j][0];
    const double l = h.a[i][i / 2][i % 2];
    const double denom = std::max(l * l, rho2);  // = l^2 + max(0, rho^2 - l^2) >= rho^2 > 0
    u[i] = Pair{r * l / denom, 0.0};
    const double a = std::abs(l);
    min_pivot = std::min(min_pivot, a);
    max_pivot = std::max(max_pivot, a);
  }
  s.damped = min_pivot < rho;
  s.min_pivot = min_pivot;
  s.rcond = max_pivot > 0.0 ? min_pivot / max_pivot : 0.0;

  if constexpr (N > 6) u[N - 1] = Pair{0.0, 1.0};
  apply_q(h, u, std::make_integer_sequence<int, 6>{});
  for (int j = 0; j < N; ++j) {
    s.x(j) = u[j][0];
    s.null(j) = N > 6 ? u[j][1] : 0.0;
  }
  return s;
}

template LqSolution<6> lq_solve<6>(const Eigen::Matrix<double, 6, 6>&, const Vec6&, double);
template LqSolution<7> lq_solve<7>(const Eigen::Matrix<double, 6, 7>&, const Vec6&, double);

}  // namespace arcsym
