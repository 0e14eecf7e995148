// The transform of one DH row from cos and sin of its twist: the one definition that
// dh_transform(), DhChain::transform() and (inlined) forward_kinematics()/chain_state() share, so
// all of them do the same operations in the same order and give the same bits. Core-private:
// included by core translation units after eigen_checked.hpp.
#pragma once

#include <cmath>

#include "arcsym/kinematics/dh_chain.hpp"
#include "sincos.hpp"

namespace arcsym::detail {

/// Rz(q) * Rx(alpha), q = theta + theta_offset, with ca = cos(alpha), sa = sin(alpha); the
/// translation Tz(b) * Tx(a) seen from F_{i-1} is [a ct, a st, b].
inline Pose rz_rx(const DhRow& row, double theta, double ca, double sa) {
  const double q = theta + row.theta_offset;
  double st, ct;
  sincos(q, st, ct);
  Pose T;
  T.R << ct, -st * ca, st * sa,  //
      st, ct * ca, -ct * sa,     //
      0.0, sa, ca;
  T.p << row.a * ct, row.a * st, row.b;
  return T;
}

}  // namespace arcsym::detail
