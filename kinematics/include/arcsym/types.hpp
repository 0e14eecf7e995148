// Fixed-size Eigen types of the core. Nothing in the core uses a dynamic size, so nothing can
// reach the heap through Eigen.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace arcsym {

/// Joints of the augmented chain: six robot joints plus the virtual joint 7 around the electrode.
inline constexpr int kChainJoints = 7;
/// Robot joints, the ones that exist and have drives.
inline constexpr int kRobotJoints = 6;

using Vec3 = Eigen::Matrix<double, 3, 1>;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Vec7 = Eigen::Matrix<double, 7, 1>;
using Mat3 = Eigen::Matrix<double, 3, 3>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat6x7 = Eigen::Matrix<double, 6, 7>;
using Mat7 = Eigen::Matrix<double, 7, 7>;

/// A rigid pose: rotation R and origin p of a frame, both in the reference frame.
struct Pose {
  Mat3 R = Mat3::Identity();
  Vec3 p = Vec3::Zero();
};

/// A twist in the paper's order t = [omega; pdot].
using Twist = Vec6;

}  // namespace arcsym
