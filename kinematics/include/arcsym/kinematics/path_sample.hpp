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

/// A five-DOF path (tip p, tool axis q per sample) completed into frames and twists one sample at
/// a time, the one way the planner, the intake's validator and the sampled paths do it: each
/// frame's x axis is the previous frame's carried over (frame_about_axis), each sample's twist is
/// the constant twist to the next frame over dt (twist_between), and the last one arrives and
/// stays (zero twist). The caller owns it.
struct FrameStream {
  Vec3 x_hint = Vec3::UnitX();  ///< x axis the next frame is completed from
  Pose pending;                 ///< the last frame pushed, waiting for its successor
  bool has_pending = false;     ///< pending holds a frame
};

/// Reads (p, q) and stream.x_hint; returns the frame (z = q normalised, x carried over, origin
/// p) and makes its x axis the stream's next hint.
Pose complete_frame(FrameStream& stream, const Vec3& p, const Vec3& q);

/// Pushes a completed frame. When one was pending, fills `out` with it and its twist to `frame`
/// over dt and returns true; `frame` is pending afterwards either way.
bool push_frame(FrameStream& stream, const Pose& frame, double dt, PathSample& out);

/// The pending frame at rest (zero twist) into `out`, and nothing pending; false when nothing was.
bool finish_frames(FrameStream& stream, PathSample& out);

/// Rotation from the axis-angle vector v (|v| = angle), Rodrigues' formula.
Mat3 rotation_from_vector(const Vec3& v);

/// Inverse of rotation_from_vector for angles below pi.
Vec3 rotation_vector(const Mat3& R);

}  // namespace arcsym
