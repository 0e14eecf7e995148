/// \file
/// The chain a robot model carries: a DH table (DhChain, the faster form) or a list of joints as
/// a URDF gives them (JointChain). Both are fixed-size values; which one a model holds is decided
/// when the model is built (from a cell file), never in the cycle, and the algorithms of
/// kinematics.hpp take either.
/// Real time: nothing here allocates (fixed-size Eigen types only) or throws, and every loop has a
/// fixed bound.
#pragma once

#include "arcsym/kinematics/dh_chain.hpp"
#include "arcsym/kinematics/joint_chain.hpp"

namespace arcsym {

/// The robot's kinematic chain as the core evaluates it: a DH table (DhChain) or a list of URDF-
/// style joints (JointChain), chosen when the chain is built. A value type of fixed size: copying
/// it never allocates.
class Chain {
 public:
  /// Which of the two forms the chain holds.
  enum class Kind : unsigned char { dh, joints };

  /// Seven zero DH rows.
  Chain() = default;
  Chain(const DhChain& dh) : kind_(Kind::dh), dh_(dh) {}  ///< NOLINT: a DH table is a chain
  Chain(const JointChain& j) : kind_(Kind::joints), joints_(j) {}  ///< NOLINT: so is a joint list

  /// The form the chain holds.
  Kind kind() const { return kind_; }
  /// The DH table (meaningful when kind() == Kind::dh).
  const DhChain& dh() const { return dh_; }
  /// The joint list (meaningful when kind() == Kind::joints).
  const JointChain& joints() const { return joints_; }

 private:
  Kind kind_ = Kind::dh;
  DhChain dh_{};
  JointChain joints_{};
};

/// The same chain as a joint list: standard DH row i = Rz(theta_i + offset_i) Tz(b_i) Tx(a_i)
/// Rx(alpha_i) becomes joint i about z with origin = the fixed part of row i-1, and the fixed
/// part of row 7 the tip. Equal kinematics, not equal bits (used to cross-check the two forms).
JointChain to_joint_chain(const DhChain& dh);

}  // namespace arcsym

namespace arcsym {

/// The six robot joints of a DH table, in the units and order it is written down.
using DhRows6 = std::array<DhRow, kRobotJoints>;

/// The augmented chain of a robot given by six standard DH rows, with the torch `tool` (the
/// electrode frame in the flange frame F_6, electrode along its z) and the virtual joint about
/// the electrode. When the torch is a pure offset along the flange's z axis, the virtual joint
/// is a seventh DH row {a 0, b tool.p.z, alpha 0} and the result is a DhChain (the paper's
/// Table 1 is such a table); otherwise a JointChain.
Chain augmented_dh_chain(const DhRows6& rows, const Pose& tool);

/// The same for six modified (Craig) DH rows, row i = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i +
/// offset_i) Tz(b_i), i.e. each row's a and alpha are those of the link before its joint; the
/// flange is the frame of joint 6. Always a JointChain.
Chain augmented_modified_dh_chain(const DhRows6& rows, const Pose& tool);

/// The augmented chain of six joints as a URDF gives them, `flange` being the fixed transform
/// from joint 6's frame to the flange (the URDF's tip link) and `tool` the torch on the flange.
Chain augmented_joint_chain(const std::array<ChainJoint, kRobotJoints>& joints, const Pose& flange,
                            const Pose& tool);

}  // namespace arcsym
