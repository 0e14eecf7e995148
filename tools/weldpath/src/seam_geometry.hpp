// Seam lines of a weld program: where the weld runs and which surfaces meet there. A seam is a
// dense list of points, each with the normal of the base member's surface (n1: the plate, the
// main pipe) and, where two members meet, of the other member's (n2: the wall, the branch pipe);
// SeamCurve makes it a C2 curve in arc length. Built-in geometries are written in the part frame
// [m, rad]; the torch angles are applied later (program_plan.hpp).
#pragma once

#include <string>
#include <vector>

#include "arcsym/kinematics/types.hpp"
#include "path_interpolation.hpp"

namespace weldpath {

struct SeamPoint {
  arcsym::Vec3 p = arcsym::Vec3::Zero();
  arcsym::Vec3 n1 = arcsym::Vec3::UnitZ();  ///< base member's outward surface normal
  arcsym::Vec3 n2 = arcsym::Vec3::Zero();   ///< other member's (zero: a single surface)
};

/// The paper's pipe-bride: a pipe of `radius` standing on a plate (normal +z) at `center`, the
/// seam around its foot from start_angle over `sweep` (counter-clockwise seen from above).
std::vector<SeamPoint> pipe_bride_seam(double radius, const arcsym::Vec3& center,
                                       double start_angle, double sweep);

/// A branch pipe on a main pipe. The main pipe's axis runs along x (turned by yaw about z)
/// through `main_axis_point`; the branch axis lies in the plane y = offset of the main pipe's
/// frame, at `axis_angle` from the main axis (pi/2: perpendicular), and meets the main pipe on
/// its top. The seam runs around the branch by the angle phi from start_angle over sweep
/// (phi = 0 on the side towards +x). Throws std::runtime_error when the branch does not fit.
struct SaddleGeometry {
  double branch_radius = 0.078;
  double main_radius = 0.2;
  double axis_angle = 1.5707963267948966;
  double offset = 0.0;
  arcsym::Vec3 main_axis_point = arcsym::Vec3(0.0, 0.6, -0.79);
  double yaw = 0.0;
  double start_angle = 0.0;
  double sweep = 6.283185307179586;
};
std::vector<SeamPoint> saddle_seam(const SaddleGeometry& g);

/// A straight fillet from `start` to `end` between a plate of normal n1 and a wall of normal n2.
std::vector<SeamPoint> fillet_seam(const arcsym::Vec3& start, const arcsym::Vec3& end,
                                   const arcsym::Vec3& n1, const arcsym::Vec3& n2);

/// A point file: CSV with the header px,py,pz,nx,ny,nz[,n2x,n2y,n2z] (metres, part frame), or
/// APT-CL whose GOTO axes are read as the surface normal. Throws "FILE:LINE: reason".
std::vector<SeamPoint> seam_from_file(const std::string& file);

/// The seam as a curve in arc length s: position, unit tangent and the normals made
/// perpendicular to the tangent.
struct SeamFrame {
  arcsym::Vec3 p, t, n1, n2;
  bool two_surfaces = false;
};
class SeamCurve {
 public:
  /// Throws std::runtime_error for fewer than two distinct points.
  explicit SeamCurve(const std::vector<SeamPoint>& points);
  SeamFrame at(double s) const;
  double length() const { return length_; }

 private:
  CubicSpline spline_;  ///< p, n1, n2 against chord length
  double length_ = 0.0;
  bool two_surfaces_ = false;
};

}  // namespace weldpath
