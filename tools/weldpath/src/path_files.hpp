// Weld paths from files, as five-DOF samples (tip p and tool axis q, part frame, metres) every
// control cycle: the form `weldpath check` validates and `weldpath send` streams. CSV files
// carry their own timing, APT-CL points are timed by a travel speed; both are interpolated
// smoothly and retimed with ramps from rest and to rest (path_interpolation.hpp).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "arcsym/kinematics/types.hpp"
#include "weld_path.hpp"

namespace weldpath {

struct PathPoint {
  arcsym::Vec3 p = arcsym::Vec3::Zero();
  arcsym::Vec3 q = arcsym::Vec3::UnitZ();  ///< unit length
};

struct TimedPoint {
  double t = 0.0;
  PathPoint point;
};

/// How a path file is timed.
struct Timing {
  double speed = 0.01;  ///< APT-CL: travel speed along the path [m/s]
  double ramp_s = 0.5;  ///< CSV and APT-CL: cosine speed ramp at the start and at the end [s]
  /// A path shorter than its ramps (they would stretch it and keep its timing nowhere): false
  /// refuses it, true runs it slowed down so the ramps fit, and says so.
  bool retime = false;
  /// A tool-axis turn of 1 rad takes as long as this much travel: a pure reorientation at one
  /// point still takes time, and the axis turns at most speed / radius [rad/s].
  double reorient_radius_m = 0.05;
};

/// The timing of a path file from the command line's --speed, --ramp-s (< 0: not given, 0.5 s)
/// and --retime: one rule for check, simulate and send.
Timing file_timing(double speed, double ramp_s_arg, bool retime);

struct LoadedPath {
  std::vector<PathPoint> samples;  ///< one per cycle
  std::string description;         ///< "file.csv (CSV, 1200 rows)" for reports
  double ramp_s = 0.0;             ///< the ramps it was timed with [s]
  double duration_s = 0.0;         ///< of the run, ramps included [s]
  double file_s = 0.0;             ///< the file's own: its time column's span, or at its speed [s]
  /// Empty, or what --retime did to a path shorter than its ramps ("retimed (--retime): ...").
  std::string retimed;
};

/// A path file by its extension: .csv is `t,px,py,pz,qx,qy,qz`, anything else APT-CL.
/// Throws std::runtime_error "FILE:LINE: reason" on a bad file, and "FILE: the path lasts ..."
/// for a path that moves for less time than its ramps take (its two ramps cover ramp_s of the
/// path's own time) unless timing.retime.
LoadedPath load_path_file(const std::string& file, double dt, const Timing& timing);

/// The samples as a WeldPath for the offline simulation: frames completed by parallel
/// transport from `first_x` (the first frame's x axis, part frame; weldctl's validator starts
/// from arcsym::firmware::first_frame_x_axis), twists by forward difference. Closed when the
/// last sample repeats the first and `may_close`; its period then excludes that repeat, so turns
/// chain sample for sample. Otherwise one pass of every sample, the last one's twist zero: what
/// weldctl runs of the file.
std::unique_ptr<WeldPath> make_sampled_path(const std::vector<PathPoint>& samples, double dt,
                                            const std::string& name,
                                            const arcsym::Vec3& first_x = arcsym::Vec3::UnitX(),
                                            bool may_close = true);

}  // namespace weldpath
