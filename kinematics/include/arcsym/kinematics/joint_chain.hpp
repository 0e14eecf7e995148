/// \file
/// A fixed-size serial chain of revolute joints in the form a URDF writes them: each joint is a
/// fixed transform from the previous joint's frame (its `origin`), then a rotation about a unit
/// axis of the frame it arrives in. After the last joint a fixed `tip` transform may follow.
///
///   T(theta) = prod_i [ origin_i * Rot(axis_i, theta_i + offset_i) ] * tip
///
/// Seven joints, as in the augmented chain: six robot joints and the virtual joint about the
/// electrode axis, whose origin is the torch (electrode frame on the flange) and whose axis is z.
/// Any DH table (standard or modified) can be written this way too; DhChain keeps the faster
/// form for those (one rotation product per row instead of two).
/// Real time: nothing here allocates (fixed-size Eigen types only) or throws, and every loop has a
/// fixed bound.
#pragma once

#include <array>

#include "arcsym/kinematics/types.hpp"

namespace arcsym {

/// One joint of a JointChain: a fixed transform from the previous joint's frame, then a rotation
/// about `axis` by the joint value plus `offset` (a URDF revolute joint).
struct ChainJoint {
  Pose origin;                ///< fixed transform from the previous joint's frame
  Vec3 axis = Vec3::UnitZ();  ///< unit rotation axis in this joint's frame
  double offset = 0.0;        ///< added to the joint variable [rad]
};

/// The augmented chain as seven joints (URDF style) and the tip frame after the last one. Fixed
/// size; never allocates.
class JointChain {
 public:
  /// the seven joints, joint 1 first
  using Joints = std::array<ChainJoint, kChainJoints>;

  /// Seven joints about z at the identity, no tip.
  JointChain() = default;
  /// The axes are used as given: the caller normalises them (the cell reader refuses a zero one).
  explicit JointChain(const Joints& joints, const Pose& tip = Pose{})
      : joints_(joints), tip_(tip) {}

  /// The seven joints.
  const Joints& joints() const { return joints_; }
  /// The fixed transform after joint 7 (identity unless built with one).
  const Pose& tip() const { return tip_; }

 private:
  Joints joints_{};
  Pose tip_{};
};

/// Rotation by angle q about the unit axis a: cos(q) I + sin(q) [a]x + (1 - cos(q)) a a^T.
Mat3 axis_rotation(const Vec3& a, double q);

}  // namespace arcsym
