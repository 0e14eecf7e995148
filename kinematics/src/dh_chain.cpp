#include "eigen_checked.hpp"

#include <cmath>

#include "arcsym/kinematics/dh_chain.hpp"
#include "dh_transform.hpp"

namespace arcsym {

DhChain::DhChain() : DhChain(Rows{}) {}

DhChain::DhChain(const Rows& rows) : rows_(rows) {
  for (int i = 0; i < kChainJoints; ++i) {
    cos_alpha_[i] = std::cos(rows_[i].alpha);
    sin_alpha_[i] = std::sin(rows_[i].alpha);
    untwisted_[i] = rows_[i].alpha == 0.0;
    no_normal_[i] = rows_[i].a == 0.0;
  }
}

Pose DhChain::transform(int i, double theta) const {
  return detail::rz_rx(rows_[i], theta, cos_alpha_[i], sin_alpha_[i]);
}

Pose dh_transform(const DhRow& row, double theta) {
  return detail::rz_rx(row, theta, std::cos(row.alpha), std::sin(row.alpha));
}

}  // namespace arcsym
