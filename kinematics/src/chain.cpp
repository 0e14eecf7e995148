#include "eigen_checked.hpp"

#include <cmath>

#include "arcsym/kinematics/chain.hpp"

namespace arcsym {

namespace {

/// Tz(b) Tx(a) Rx(alpha): the part of a standard DH row after its joint rotation.
Pose dh_fixed_part(const DhRow& row) {
  const double ca = std::cos(row.alpha), sa = std::sin(row.alpha);
  Pose T;
  T.R << 1.0, 0.0, 0.0,  //
      0.0, ca, -sa,      //
      0.0, sa, ca;
  T.p << row.a, 0.0, row.b;
  return T;
}

Pose compose(const Pose& a, const Pose& b) {
  Pose T;
  T.R = a.R * b.R;
  T.p = a.p + a.R * b.p;
  return T;
}

}  // namespace

JointChain to_joint_chain(const DhChain& dh) {
  JointChain::Joints j{};
  for (int i = 0; i < kChainJoints; ++i) {
    if (i > 0) j[i].origin = dh_fixed_part(dh.rows()[i - 1]);
    j[i].axis = Vec3::UnitZ();
    j[i].offset = dh.rows()[i].theta_offset;
  }
  return JointChain(j, dh_fixed_part(dh.rows()[kChainJoints - 1]));
}

Chain augmented_dh_chain(const DhRows6& rows, const Pose& tool) {
  const bool along_z = tool.R == Mat3::Identity() && tool.p.x() == 0.0 && tool.p.y() == 0.0;
  if (along_z) {
    DhChain::Rows r{};
    for (int i = 0; i < kRobotJoints; ++i) r[i] = rows[i];
    r[kRobotJoints] = DhRow{0.0, tool.p.z(), 0.0, 0.0};
    return DhChain(r);
  }
  JointChain::Joints j{};
  for (int i = 0; i < kRobotJoints; ++i) {
    if (i > 0) j[i].origin = dh_fixed_part(rows[i - 1]);
    j[i].offset = rows[i].theta_offset;
  }
  j[kRobotJoints].origin = compose(dh_fixed_part(rows[kRobotJoints - 1]), tool);
  return JointChain(j);
}

Chain augmented_modified_dh_chain(const DhRows6& rows, const Pose& tool) {
  // Row i's Rx(alpha) Tx(a) and the previous row's Tz(b) are all fixed: they form joint i's
  // origin; the last row's Tz(b) leads to the flange.
  JointChain::Joints j{};
  for (int i = 0; i < kRobotJoints; ++i) {
    Pose o;
    const double ca = std::cos(rows[i].alpha), sa = std::sin(rows[i].alpha);
    o.R << 1.0, 0.0, 0.0, 0.0, ca, -sa, 0.0, sa, ca;
    o.p << rows[i].a, 0.0, 0.0;
    if (i > 0) {
      Pose tz;
      tz.p << 0.0, 0.0, rows[i - 1].b;
      o = compose(tz, o);
    }
    j[i].origin = o;
    j[i].offset = rows[i].theta_offset;
  }
  Pose flange;
  flange.p << 0.0, 0.0, rows[kRobotJoints - 1].b;
  j[kRobotJoints].origin = compose(flange, tool);
  return JointChain(j);
}

Chain augmented_joint_chain(const std::array<ChainJoint, kRobotJoints>& joints, const Pose& flange,
                            const Pose& tool) {
  JointChain::Joints j{};
  for (int i = 0; i < kRobotJoints; ++i) j[i] = joints[i];
  j[kRobotJoints].origin = compose(flange, tool);
  j[kRobotJoints].axis = Vec3::UnitZ();
  return JointChain(j);
}

}  // namespace arcsym
