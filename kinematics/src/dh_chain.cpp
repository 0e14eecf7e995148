#include "eigen_checked.hpp"

#include <cmath>

#include "arcsym/dh_chain.hpp"

namespace arcsym {

namespace {

/// Rz(q) * Rx(alpha) with ca = cos(alpha), sa = sin(alpha); the translation Tz(b) * Tx(a) seen
/// from F_{i-1} is [a ct, a st, b]. The one place both transforms compute, so they cannot differ.
Pose rz_rx(const DhRow& row, double theta, double ca, double sa) {
  const double q = theta + row.theta_offset;
  const double ct = std::cos(q), st = std::sin(q);
  Pose T;
  T.R << ct, -st * ca, st * sa,  //
      st, ct * ca, -ct * sa,     //
      0.0, sa, ca;
  T.p << row.a * ct, row.a * st, row.b;
  return T;
}

}  // namespace

DhChain::DhChain() : DhChain(Rows{}) {}

DhChain::DhChain(const Rows& rows) : rows_(rows) {
  for (int i = 0; i < kChainJoints; ++i) {
    cos_alpha_[i] = std::cos(rows_[i].alpha);
    sin_alpha_[i] = std::sin(rows_[i].alpha);
  }
}

Pose DhChain::transform(int i, double theta) const {
  return rz_rx(rows_[i], theta, cos_alpha_[i], sin_alpha_[i]);
}

Pose dh_transform(const DhRow& row, double theta) {
  return rz_rx(row, theta, std::cos(row.alpha), std::sin(row.alpha));
}

}  // namespace arcsym
