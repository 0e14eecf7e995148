/// \file
/// Fixed-size Eigen types of the core. Nothing in the core uses a dynamic size, so nothing can
/// reach the heap through Eigen.
/// Real time: nothing here allocates (fixed-size Eigen types only) or throws, and every loop has a
/// fixed bound.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace arcsym {

/// Joints of the augmented chain: six robot joints plus the virtual joint 7 around the electrode.
inline constexpr int kChainJoints = 7;
/// Robot joints, the ones that exist and have drives.
inline constexpr int kRobotJoints = 6;

/// 3-vector (positions [m], rotation vectors [rad], axes)
using Vec3 = Eigen::Matrix<double, 3, 1>;
/// 6-vector (twists [omega; pdot], six-joint values)
using Vec6 = Eigen::Matrix<double, 6, 1>;
/// 7-vector (joint values of the augmented chain, theta(6) the virtual joint)
using Vec7 = Eigen::Matrix<double, 7, 1>;
/// 3x3 matrix (rotations)
using Mat3 = Eigen::Matrix<double, 3, 3>;
/// 6x6 matrix (the six-joint Jacobian)
using Mat6 = Eigen::Matrix<double, 6, 6>;
/// 6x7 matrix (the augmented Jacobian J_w)
using Mat6x7 = Eigen::Matrix<double, 6, 7>;
/// 7x7 matrix
using Mat7 = Eigen::Matrix<double, 7, 7>;

/// A rigid pose: rotation R and origin p of a frame, both in the reference frame.
struct Pose {
  Mat3 R = Mat3::Identity();  ///< rotation of the frame in the reference frame
  Vec3 p = Vec3::Zero();      ///< origin of the frame in the reference frame [m]
};

/// A twist in the paper's order t = [omega; pdot].
using Twist = Vec6;

}  // namespace arcsym
