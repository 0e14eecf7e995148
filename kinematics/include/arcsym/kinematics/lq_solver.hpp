/// \file
/// Householder LQ of a wide Jacobian (the paper's "orthogonalization scheme", Arenson et al.).
///
/// J (6 x N, N = 6 or 7) is reduced from the right by six Householder reflections,
/// J H_1 ... H_6 = [L 0], so J = [L 0] Q^T with Q = H_1 ... H_6 and L lower-triangular. Then
///   minimum-norm solution   x = Q [L^-1 t; 0]        (forward substitution, no J J^T, no J^+)
///   null-space direction    n = Q e_N                (N = 7 only; J n = 0, |n| = 1)
/// so the problem keeps the condition number of J instead of its square.
///
/// Singularity guard: forward substitution never divides by an unchecked pivot. Each pivot l_ii
/// is used as l_ii / (l_ii^2 + lambda_i^2) with lambda_i^2 = max(0, rho^2 - l_ii^2), rho being the
/// configured pivot floor: exact where |l_ii| >= rho, damped least squares (in the rotated
/// coordinates, where damping is the same as damping J itself since Q is orthogonal) below it.
/// The operation count does not depend on the data.
///
/// Hand-written rather than Eigen's HouseholderQR on J^T: that one, even at fixed size, compiles
/// its blocked path with references to free() and thread-safe function statics (cache-size
/// queries), which the core's no-heap rule forbids at link level. Six reflections on a 6 x 7
/// matrix are a few dozen lines, with every loop bound fixed at compile time.
/// Real time: nothing here allocates (fixed-size Eigen types only) or throws, and every loop has a
/// fixed bound.
#pragma once

#include "arcsym/kinematics/types.hpp"

namespace arcsym {

template <int N>
/// The LQ solve's answer for a 6 x N Jacobian (N = 6 for the six-joint solve, 7 for the augmented
/// chain); the units of x are those of t divided by those of J.
struct LqSolution {
  Eigen::Matrix<double, N, 1> x;     ///< minimum-norm (or damped, see `damped`) solution
  Eigen::Matrix<double, N, 1> null;  ///< unit null-space direction (zero when N == 6)
  double rcond = 0.0;                ///< min|l_ii| / max|l_ii|: conditioning figure of L
  double min_pivot = 0.0;            ///< min|l_ii|, in the units of J
  bool damped = false;               ///< true when a pivot fell below the floor
};

/// Minimum-norm solution of J x = t and the null-space direction of J. pivot_floor > 0.
template <int N>
LqSolution<N> lq_solve(const Eigen::Matrix<double, 6, N>& J, const Vec6& t, double pivot_floor);

/// The six-joint instance, compiled once in the library.
extern template LqSolution<6> lq_solve<6>(const Eigen::Matrix<double, 6, 6>&, const Vec6&, double);
/// The augmented-chain instance, compiled once in the library.
extern template LqSolution<7> lq_solve<7>(const Eigen::Matrix<double, 6, 7>&, const Vec6&, double);

}  // namespace arcsym
