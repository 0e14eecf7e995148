#include "eigen_checked.hpp"

#include <cmath>

#include "arcsym/kinematics/path_sample.hpp"
#include "small_angle.hpp"

namespace arcsym {

PathSample to_base_frame(const Pose& part_in_base, const PathSample& in_part) {
  PathSample s;
  s.pose.R = part_in_base.R * in_part.pose.R;
  s.pose.p = part_in_base.R * in_part.pose.p + part_in_base.p;
  s.twist.head<3>() = part_in_base.R * in_part.twist.head<3>();
  s.twist.tail<3>() = part_in_base.R * in_part.twist.tail<3>();
  return s;
}

Mat3 frame_about_axis(const Vec3& q, const Vec3& x_hint) {
  const Vec3 z = q.normalized();
  Vec3 x = x_hint - z * z.dot(x_hint);
  if (x.norm() < 1e-9) {
    // x_hint parallel to q: take the base axis least aligned with q.
    const Vec3 a = std::abs(z.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    x = a - z * z.dot(a);
  }
  x.normalize();
  Mat3 R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return R;
}

Pose complete_frame(FrameStream& stream, const Vec3& p, const Vec3& q) {
  Pose f;
  f.R = frame_about_axis(q, stream.x_hint);
  f.p = p;
  stream.x_hint = f.R.col(0);
  return f;
}

bool push_frame(FrameStream& stream, const Pose& frame, double dt, PathSample& out) {
  const bool emitted = stream.has_pending;
  if (emitted) {
    out.pose = stream.pending;
    out.twist = twist_between(stream.pending, frame, dt);
  }
  stream.pending = frame;
  stream.has_pending = true;
  return emitted;
}

bool finish_frames(FrameStream& stream, PathSample& out) {
  if (!stream.has_pending) return false;
  out.pose = stream.pending;
  out.twist.setZero();
  stream.has_pending = false;
  return true;
}

Mat3 rotation_from_vector(const Vec3& v) {
  const double angle = v.norm();
  if (angle < 1e-12) {
    Mat3 R = Mat3::Identity();
    R(0, 1) = -v.z(), R(0, 2) = v.y();
    R(1, 0) = v.z(), R(1, 2) = -v.x();
    R(2, 0) = -v.y(), R(2, 1) = v.x();
    return R;
  }
  return Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
}

Vec3 rotation_vector(const Mat3& R) {
  // The skew part gives 2 sin(angle) * axis, the trace 1 + 2 cos(angle).
  const Vec3 s(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
  const double sin2 = s.norm();
  const double cos2 = R.trace() - 1.0;
  const double angle = detail::angle_of(sin2, cos2);
  if (cos2 > -1.99) {  // angle below ~174 deg: the skew part is well conditioned
    if (sin2 < 1e-300) return Vec3::Zero();
    return s * (angle / sin2);
  }
  // Near pi the skew part vanishes; the symmetric part is (1 - cos) a a^T + cos I.
  const double c = 0.5 * cos2;
  const Mat3 B = 0.5 * (R + R.transpose()) - c * Mat3::Identity();
  int i = 0;
  B.diagonal().maxCoeff(&i);
  Vec3 a = B.col(i) / std::sqrt(B(i, i) * (1.0 - c));
  if (a.dot(s) < 0.0) a = -a;  // the skew part still carries the sign for angle < pi
  return a.normalized() * angle;
}

Twist twist_between(const Pose& a, const Pose& b, double dt) {
  Twist t;
  t.head<3>() = rotation_vector(b.R * a.R.transpose()) / dt;
  t.tail<3>() = (b.p - a.p) / dt;
  return t;
}

}  // namespace arcsym
