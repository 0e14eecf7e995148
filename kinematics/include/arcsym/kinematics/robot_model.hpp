/// \file
/// The robot the controller drives: its augmented chain (robot joints, torch, virtual joint),
/// joint limits and mid-joint position. Built once from a cell description; read-only after.
/// Real time: nothing here allocates (fixed-size Eigen types only) or throws, and every loop has a
/// fixed bound.
#pragma once

#include "arcsym/kinematics/chain.hpp"

namespace arcsym {

/// Lower and upper joint limits of the six robot joints [rad].
struct JointLimits {
  Vec6 min = Vec6::Constant(-3.14159);  ///< lower limit of each joint [rad]
  Vec6 max = Vec6::Constant(3.14159);   ///< upper limit of each joint [rad]
};

/// A robot as the controller sees it: the augmented chain, the torch, the joint limits and the mid-
/// joint position theta_R. Plain fixed-size data.
struct RobotModel {
  Chain chain;         ///< seven joints; joint 7 is the virtual joint about the electrode axis
  Pose tool;           ///< the electrode frame (tool frame at theta_7 = 0) in the flange frame
  JointLimits limits;  ///< robot joints only; the virtual joint has none
  Vec6 theta_R = Vec6::Zero();  ///< mid-joint position used as theta-bar by the "mid" strategy
};

/// The paper's Table 1: Puma 560 with a generic arc-welding torch, the virtual joint 7, the
/// paper's theta_R = [0, -pi/2, pi/2, 0, 0, 0], and puma560_limits().
RobotModel puma560_welding_torch();

/// Puma 560 joint limits of Wang & Chen (1991) as Corke's toolbox lists them, mapped to Table 1's
/// sign convention. Corke (standard DH, mdl_puma560) gives, in degrees,
///   q1 [-160, 160], q2 [-45, 225], q3 [-225, 45], q4 [-110, 170], q5 [-100, 100], q6 [-266, 266].
/// Table 1 flips the alphas of rows 1, 3, 4, 5 and the sign of a_3 relative to Corke's table: its
/// frames F_0, F_1, F_3, F_4, F_5 are Corke's turned by pi about their z axes. A frame turned
/// about its own z axis shifts the joint variable of the next row by +pi and of its own row by
/// -pi, so theta2 = q2 - pi and theta3 = q3 + pi; joints 1, 4, 5, 6 keep their values. Corke's
/// "ready" pose qr = [0, pi/2, -pi/2, 0, 0, 0] maps to the paper's theta_R, and the mapped limits
///   theta1 [-160, 160], theta2 [-225, 45], theta3 [-45, 225],
///   theta4 [-110, 170], theta5 [-100, 100], theta6 [-266, 266]  (degrees)
/// have midpoints [0, -90, 90, 30, 0, 0]: all but joint 4 agree with the paper's theta_R (the
/// unit test pins the mapping against KDL built from Corke's table).
JointLimits puma560_limits();

/// Allowable deviations Delta-theta_i = (max_i - min_i) / 2, giving W_ii = 1 / Delta-theta_i^2.
Vec6 half_ranges(const JointLimits& limits);

/// Smallest distance of each joint to its nearer limit (negative when outside).
Vec6 limit_margins(const JointLimits& limits, const Vec6& theta);

}  // namespace arcsym
