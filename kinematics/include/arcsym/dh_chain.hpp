// A fixed-size serial chain in standard Denavit-Hartenberg form, as Table 1 of the paper uses it:
// A_i = Rz(theta_i) * Tz(b_i) * Tx(a_i) * Rx(alpha_i); frame F_i carries the axis of joint i+1.
#pragma once

#include <array>

#include "arcsym/types.hpp"

namespace arcsym {

struct DhRow {
  double a = 0.0;             ///< common-normal length along x_i [m]
  double b = 0.0;             ///< offset along z_{i-1} [m]
  double alpha = 0.0;         ///< twist about x_i [rad]
  double theta_offset = 0.0;  ///< added to the joint variable (0 for Table 1)
};

struct DhChain {
  std::array<DhRow, kChainJoints> rows{};
};

/// The homogeneous transform of one row, as rotation and translation.
Pose dh_transform(const DhRow& row, double theta);

}  // namespace arcsym
