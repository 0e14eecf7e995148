/// \file
/// What a weld path gives the controller each cycle: the desired tool frame and its twist.
/// Real time: nothing here allocates (fixed-size Eigen types only) or throws, and every loop has a
/// fixed bound.
#pragma once

#include "arcsym/kinematics/types.hpp"

namespace arcsym {

/// Desired frame of F_7 (z axis = electrode axis q, pointing toward the tool-holding end) and its
/// twist [omega; pdot], all in the robot base frame. The rotation about z is the controller's
/// to choose: with the augmented chain the virtual joint absorbs it.
struct PathSample {
  Pose pose;                    ///< desired frame of F_7 (R, and p in m)
  Twist twist = Twist::Zero();  ///< desired twist [omega; pdot] (rad/s, m/s)
};

/// Re-express a sample given in the part frame P in the base frame, P being at `part_in_base`.
PathSample to_base_frame(const Pose& part_in_base, const PathSample& in_part);

/// A frame whose z axis is q (normalised): x is x_hint made orthogonal to q (parallel transport
/// of the previous frame's x axis), y = z x x. Falls back to a fixed axis if x_hint is parallel
/// to q. The rotation about q is free, so any consistent completion is a valid target.
Mat3 frame_about_axis(const Vec3& q, const Vec3& x_hint);

/// The constant twist that carries pose a into pose b in dt (rotation vector of R_b R_a^T / dt).
Twist twist_between(const Pose& a, const Pose& b, double dt);

/// Rotation from the axis-angle vector v (|v| = angle), Rodrigues' formula.
Mat3 rotation_from_vector(const Vec3& v);

/// Inverse of rotation_from_vector for angles below pi.
Vec3 rotation_vector(const Mat3& R);

}  // namespace arcsym
