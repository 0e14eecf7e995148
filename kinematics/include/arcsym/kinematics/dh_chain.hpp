/// \file
/// A fixed-size serial chain in standard Denavit-Hartenberg form, as Table 1 of the paper uses it:
/// A_i = Rz(theta_i) * Tz(b_i) * Tx(a_i) * Rx(alpha_i); frame F_i carries the axis of joint i+1.
/// Real time: nothing here allocates (fixed-size Eigen types only) or throws, and every loop has a
/// fixed bound.
#pragma once

#include <array>

#include "arcsym/kinematics/types.hpp"

namespace arcsym {

/// One row of the table, as it is written down.
struct DhRow {
  double a = 0.0;             ///< common-normal length along x_i [m]
  double b = 0.0;             ///< offset along z_{i-1} [m]
  double alpha = 0.0;         ///< twist about x_i [rad]
  double theta_offset = 0.0;  ///< added to the joint variable (0 for Table 1)
};

/// The seven rows of the augmented chain, and cos(alpha_i), sin(alpha_i) of each row's constant
/// twist, computed once when the chain is built instead of on every transform (two of the four
/// libm calls per row per cycle). The rows can be set only by building a chain, so the cached
/// values always belong to the rows beside them: to change a row, copy rows(), edit the copy and
/// build a new DhChain from it. transform(i, theta) gives the bits of dh_transform(rows()[i],
/// theta): the same libm calls on the same values, then the same products in the same order.
class DhChain {
 public:
  /// the seven rows of the chain, joint 1 first
  using Rows = std::array<DhRow, kChainJoints>;

  /// Seven zero rows (alpha = 0).
  DhChain();
  /// A chain of the given rows; computes each row's cos(alpha), sin(alpha) once.
  explicit DhChain(const Rows& rows);

  /// The rows the chain was built from.
  const Rows& rows() const { return rows_; }
  /// cos and sin of row i's twist, as computed when the chain was built (0 <= i < kChainJoints).
  double cos_alpha(int i) const { return cos_alpha_[i]; }
  /// sin(alpha_i) of row i, as computed when the chain was built (0 <= i < kChainJoints).
  double sin_alpha(int i) const { return sin_alpha_[i]; }

  /// Whether row i has no twist (alpha == 0, so cos 1 and sin 0 exactly, as the virtual joint
  /// has) or no common normal (a == 0): chain_state() then leaves out the products by exact zeros
  /// and ones, which cannot change a result (see chain_state()).
  bool untwisted(int i) const { return untwisted_[i]; }
  /// Whether row i has no common normal (a == 0), the second case above.
  bool no_normal(int i) const { return no_normal_[i]; }

  /// The homogeneous transform of row i (0 <= i < kChainJoints) at joint value theta.
  Pose transform(int i, double theta) const;

 private:
  Rows rows_{};
  std::array<double, kChainJoints> cos_alpha_{};
  std::array<double, kChainJoints> sin_alpha_{};
  std::array<bool, kChainJoints> untwisted_{};
  std::array<bool, kChainJoints> no_normal_{};
};

/// The homogeneous transform of one row, as rotation and translation (computes cos and sin of
/// the row's alpha; a chain's transform() has them already).
Pose dh_transform(const DhRow& row, double theta);

}  // namespace arcsym
