#include "eigen_checked.hpp"

#include "arcsym/kinematics.hpp"
#include "dh_transform.hpp"

namespace arcsym {

Pose forward_kinematics(const DhChain& chain, const Vec7& theta) {
  Pose T;
  for (int i = 0; i < kChainJoints; ++i) {
    const Pose A = detail::rz_rx(chain.rows()[i], theta(i), chain.cos_alpha(i), chain.sin_alpha(i));
    T.p += T.R * A.p;
    T.R = T.R * A.R;
  }
  return T;
}

ChainState chain_state(const DhChain& chain, const Vec7& theta) {
  // Frame F_{i-1} (origin and z axis) is what joint i turns about; collect them on the way out.
  Vec3 origin[kChainJoints];
  Vec3 axis[kChainJoints];
  Pose T;
  for (int i = 0; i < kChainJoints; ++i) {
    origin[i] = T.p;
    axis[i] = T.R.col(2);
    const Pose A = detail::rz_rx(chain.rows()[i], theta(i), chain.cos_alpha(i), chain.sin_alpha(i));
    T.p += T.R * A.p;
    T.R = T.R * A.R;
  }
  ChainState s;
  s.tool = T;
  for (int i = 0; i < kChainJoints; ++i) {
    s.J.block<3, 1>(0, i) = axis[i];
    s.J.block<3, 1>(3, i) = axis[i].cross(T.p - origin[i]);
  }
  return s;
}

}  // namespace arcsym
