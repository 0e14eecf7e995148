#include "eigen_checked.hpp"

#include <cstring>

#include "arcsym/kinematics/kinematics.hpp"
#include "dh_transform.hpp"
#include "pair.hpp"
#include "sincos.hpp"

namespace arcsym {

namespace {

/// cos and sin of the seven joint angles q_i = theta(i) + offset(i), computed in four pairs
/// before the chain is walked (they do not depend on it).
struct JointTrig {
  double c[kChainJoints + 1];
  double s[kChainJoints + 1];
};

template <class Offset>
inline JointTrig joint_trig(const Vec7& theta, Offset offset) {
  JointTrig t;
#pragma GCC unroll 4
  for (int i = 0; i < kChainJoints; i += 2) {
    const bool last = i + 1 == kChainJoints;
    const detail::Pair q = {theta(i) + offset(i), last ? 0.0 : theta(i + 1) + offset(i + 1)};
    detail::Pair s, c;
    detail::sincos(q, s, c);
    t.s[i] = s[0];
    t.c[i] = c[0];
    t.s[i + 1] = s[1];
    t.c[i + 1] = c[1];
  }
  return t;
}

inline JointTrig joint_trig(const DhChain& chain, const Vec7& theta) {
  return joint_trig(theta,
                    [&](int i) { return chain.rows()[static_cast<std::size_t>(i)].theta_offset; });
}

inline JointTrig joint_trig(const JointChain& chain, const Vec7& theta) {
  return joint_trig(theta,
                    [&](int i) { return chain.joints()[static_cast<std::size_t>(i)].offset; });
}

/// J's columns from the joints' axes and origins and the tool's position: column i is
/// [axis_i; axis_i x (p - origin_i)]. Each column is written as the three pairs of rows (0 1,
/// 2 3, 4 5) that lq_solve() loads it as: a 16-byte load of two doubles stored one by one cannot
/// take its value from the store queue and waits for both stores to reach the cache, and the
/// cycle's next step starts with those loads.
inline void store_jacobian(Mat6x7& J, const Vec3 (&axis)[kChainJoints],
                           const Vec3 (&origin)[kChainJoints], const Vec3& p) {
  static_assert(!Mat6x7::IsRowMajor && sizeof(Mat6x7) == sizeof(double) * 6 * kChainJoints,
                "J's columns are six consecutive doubles each");
#pragma GCC unroll 7
  for (int i = 0; i < kChainJoints; ++i) {
    const Vec3& a = axis[i];
    const Vec3 l = a.cross(p - origin[i]);
    const detail::Pair column[3] = {{a(0), a(1)}, {a(2), l(0)}, {l(1), l(2)}};
    std::memcpy(J.data() + 6 * i, column, sizeof(column));
  }
}

/// T <- T * A_i for DH row i at joint value theta, written out so that the products by the
/// row's exact zeros and ones are left out: A_i's (2,0) entry is always 0; an untwisted row
/// (alpha = 0: the virtual joint, a pure rotation about the tool z axis) has cos 1 and sin 0,
/// so its rotation turns columns 0 and 1 only and leaves column 2 as it is; a row without a
/// common normal (a = 0) moves the origin along z only. A product by an exact 0 adds +-0 to the
/// other terms and one by 1 is exact, so leaving them out gives the same bits as the full 3x3
/// product (except the sign of a result that is exactly zero). The remaining sums are added in
/// the order Eigen's fixed-size product uses here ((t0 + t1) + t2 in rows 0 and 1, which it
/// computes as a packet, t0 + (t1 + t2) in row 2), so a general row gives its bits too; the
/// benchmark's agreement check and the trajectory checksums in the tests hold it to that.
/// ct, st: cos and sin of the joint angle theta_i + theta_offset_i. Always inlined, and its
/// callers' loops unrolled, so that T stays in registers from one row to the next instead of
/// going through memory on the chain's critical path.
[[gnu::always_inline]] inline void dh_step(Pose& T, const DhChain& chain, int i, double ct,
                                           double st) {
  const DhRow& row = chain.rows()[static_cast<std::size_t>(i)];
  Mat3& R = T.R;
  Vec3& p = T.p;
  // p += R * [a ct, a st, b]
  if (chain.no_normal(i)) {
    for (int r = 0; r < 3; ++r) p(r) += R(r, 2) * row.b;
  } else {
    const double x0 = row.a * ct, x1 = row.a * st, x2 = row.b;
    p(0) += (R(0, 0) * x0 + R(0, 1) * x1) + R(0, 2) * x2;
    p(1) += (R(1, 0) * x0 + R(1, 1) * x1) + R(1, 2) * x2;
    p(2) += R(2, 0) * x0 + (R(2, 1) * x1 + R(2, 2) * x2);
  }
  // R <- R * Rz(q) Rx(alpha) = R * [ct, -st ca, st sa; st, ct ca, -ct sa; 0, sa, ca]
  double c0[3], c1[3];
  if (chain.untwisted(i)) {
    for (int r = 0; r < 3; ++r) {
      c0[r] = R(r, 0) * ct + R(r, 1) * st;
      c1[r] = R(r, 0) * -st + R(r, 1) * ct;
    }
  } else {
    const double ca = chain.cos_alpha(i), sa = chain.sin_alpha(i);
    const double b01 = -st * ca, b11 = ct * ca, b02 = st * sa, b12 = -ct * sa;
    double c2[3];
    for (int r = 0; r < 2; ++r) {
      c0[r] = R(r, 0) * ct + R(r, 1) * st;
      c1[r] = (R(r, 0) * b01 + R(r, 1) * b11) + R(r, 2) * sa;
      c2[r] = (R(r, 0) * b02 + R(r, 1) * b12) + R(r, 2) * ca;
    }
    c0[2] = R(2, 0) * ct + R(2, 1) * st;
    c1[2] = R(2, 0) * b01 + (R(2, 1) * b11 + R(2, 2) * sa);
    c2[2] = R(2, 0) * b02 + (R(2, 1) * b12 + R(2, 2) * ca);
    for (int r = 0; r < 3; ++r) R(r, 2) = c2[r];
  }
  for (int r = 0; r < 3; ++r) {
    R(r, 0) = c0[r];
    R(r, 1) = c1[r];
  }
}

}  // namespace

void joint_sin_cos(double q, double& s, double& c) {
  detail::sincos(q, s, c);
}

Pose forward_kinematics(const DhChain& chain, const Vec7& theta) {
  const JointTrig t = joint_trig(chain, theta);
  Pose T;
  for (int i = 0; i < kChainJoints; ++i) dh_step(T, chain, i, t.c[i], t.s[i]);
  return T;
}

ChainState chain_state(const DhChain& chain, const Vec7& theta) {
  // Frame F_{i-1} (origin and z axis) is what joint i turns about; collect them on the way out.
  Vec3 origin[kChainJoints];
  Vec3 axis[kChainJoints];
  const JointTrig t = joint_trig(chain, theta);
  Pose T;
#pragma GCC unroll 7
  for (int i = 0; i < kChainJoints; ++i) {
    origin[i] = T.p;
    axis[i] = T.R.col(2);
    dh_step(T, chain, i, t.c[i], t.s[i]);
  }
  ChainState s;
  s.tool = T;
  store_jacobian(s.J, axis, origin, T.p);
  return s;
}

namespace {

/// Rotation by the angle whose cos and sin are c and s about the unit axis a (Rodrigues).
inline Mat3 axis_rotation(const Vec3& a, double c, double s) {
  const double v = 1.0 - c;
  Mat3 R;
  R << c + v * a.x() * a.x(), v * a.x() * a.y() - s * a.z(), v * a.x() * a.z() + s * a.y(),  //
      v * a.y() * a.x() + s * a.z(), c + v * a.y() * a.y(), v * a.y() * a.z() - s * a.x(),   //
      v * a.z() * a.x() - s * a.y(), v * a.z() * a.y() + s * a.x(), c + v * a.z() * a.z();
  return R;
}

/// T <- T * origin: on to the frame of joint j, whose axis passes through its origin.
inline void to_joint_frame(Pose& T, const ChainJoint& j) {
  T.p += T.R * j.origin.p;
  T.R = T.R * j.origin.R;
}

/// T <- T * Rot(axis, q + offset), given c and s of q + offset: the joint's rotation (its origin
/// stays where it is).
inline void turn_joint(Pose& T, const ChainJoint& j, double c, double s) {
  T.R = T.R * axis_rotation(j.axis, c, s);
}

}  // namespace

Mat3 axis_rotation(const Vec3& a, double q) {
  double s, c;
  detail::sincos(q, s, c);
  return axis_rotation(a, c, s);
}

Pose forward_kinematics(const JointChain& chain, const Vec7& theta) {
  const JointTrig t = joint_trig(chain, theta);
  Pose T;
  for (int i = 0; i < kChainJoints; ++i) {
    to_joint_frame(T, chain.joints()[i]);
    turn_joint(T, chain.joints()[i], t.c[i], t.s[i]);
  }
  T.p += T.R * chain.tip().p;
  T.R = T.R * chain.tip().R;
  return T;
}

ChainState chain_state(const JointChain& chain, const Vec7& theta) {
  // Joint i turns about its axis through the origin of the frame its fixed transform leads to;
  // the rotation leaves that point and that axis where they are.
  Vec3 origin[kChainJoints];
  Vec3 axis[kChainJoints];
  const JointTrig t = joint_trig(chain, theta);
  Pose T;
  for (int i = 0; i < kChainJoints; ++i) {
    const ChainJoint& j = chain.joints()[i];
    to_joint_frame(T, j);
    origin[i] = T.p;
    axis[i] = T.R * j.axis;
    turn_joint(T, j, t.c[i], t.s[i]);
  }
  T.p += T.R * chain.tip().p;
  T.R = T.R * chain.tip().R;
  ChainState s;
  s.tool = T;
  store_jacobian(s.J, axis, origin, T.p);
  return s;
}

Pose forward_kinematics(const Chain& chain, const Vec7& theta) {
  return chain.kind() == Chain::Kind::dh ? forward_kinematics(chain.dh(), theta)
                                         : forward_kinematics(chain.joints(), theta);
}

ChainState chain_state(const Chain& chain, const Vec7& theta) {
  return chain.kind() == Chain::Kind::dh ? chain_state(chain.dh(), theta)
                                         : chain_state(chain.joints(), theta);
}

Pose flange_frame(const Chain& chain, const Pose& tool, const Vec6& theta) {
  Pose T;
  if (chain.kind() == Chain::Kind::dh) {
    for (int i = 0; i < kRobotJoints; ++i) {
      const DhChain& d = chain.dh();
      const Pose A = detail::rz_rx(d.rows()[i], theta(i), d.cos_alpha(i), d.sin_alpha(i));
      T.p += T.R * A.p;
      T.R = T.R * A.R;
    }
    return T;
  }
  for (int i = 0; i < kRobotJoints; ++i) {
    const ChainJoint& j = chain.joints().joints()[i];
    to_joint_frame(T, j);
    T.R = T.R * axis_rotation(j.axis, theta(i) + j.offset);
  }
  const Pose& o = chain.joints().joints()[kRobotJoints].origin;
  const Mat3 R = T.R * o.R * tool.R.transpose();
  T.p += T.R * o.p - R * tool.p;
  T.R = R;
  return T;
}

}  // namespace arcsym
