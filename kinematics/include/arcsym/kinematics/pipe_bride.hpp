/// \file
/// The paper's pipe-bride weld (eqs. 9-10): a circle of radius r in a horizontal plane with the
/// torch tilted by beta from the vertical and turning once about it per revolution.
///   p(t) = [r cos(w t), cy + r sin(w t), cz],  R(t) = Rz(alpha) Rx(beta),
///   alpha = pi/2 + w t,  beta = -3 pi / 4,  w = 2 pi / T.
/// The paper prints R(2,3) as cos(alpha) cos(beta); for R to be Rz(alpha) Rx(beta), a rotation,
/// it must be -cos(alpha) sin(beta) (a unit test keeps R orthonormal).
/// Real time: nothing here allocates (fixed-size Eigen types only) or throws, and every loop has a
/// fixed bound.
#pragma once

#include "arcsym/kinematics/path_sample.hpp"

namespace arcsym {

/// The pipe-bride weld's parameters (eqs. 9-10), in the part frame: lengths in m, angles in rad,
/// times in s.
struct PipeBride {
  double period_s = 280.0;              ///< T, one turn
  double radius_m = 0.1;                ///< r
  Vec3 center = Vec3(0.0, 0.6, -0.59);  ///< circle centre in the part frame
  /// torch tilt from the vertical [rad] (eq. 10's beta)
  double beta = -0.75 * 3.14159265358979323846;
};

/// The paper's eq. 10 rotation.
Mat3 pipe_bride_rotation(const PipeBride& path, double t);

/// Frame and exact twist at time t (t may exceed one period: the path repeats).
/// omega = [0, 0, w] since Rx(beta) is constant; pdot = r w [-sin(w t), cos(w t), 0].
PathSample pipe_bride_sample(const PipeBride& path, double t);

/// A run of the pipe-bride as a machine executes it: `turns` turns, starting from rest and
/// ending at rest. The path parameter tau advances at rate sigma(t), a cosine ramp from 0 to 1
/// over ramp_s at the start and back to 0 over ramp_s at the end, so tau runs from 0 to
/// turns * T in turns * T + ramp_s seconds. Closed form in t: no accumulated error, and the
/// host's prediction and the controller's samples are the same bits.
struct PipeBrideRun {
  /// the weld's circle and torch tilt; period_s is the time of one turn at full speed
  PipeBride path;
  int turns = 1;        ///< turns in the run
  double ramp_s = 1.0;  ///< 0: start and stop at full speed
};

/// Duration of the run [s].
double pipe_bride_run_duration(const PipeBrideRun& run);

/// Sample at run time t in [0, duration]: frame at tau(t), twist scaled by sigma(t).
PathSample pipe_bride_run_sample(const PipeBrideRun& run, double t);

}  // namespace arcsym
