// Weld paths from files, as five-DOF samples (tip p and tool axis q, part frame, metres) every
// control cycle: the form `weldpath check` validates and `weldpath send` streams. CSV files
// carry their own timing (resampled to the cycle); APT-CL files are polylines timed by a travel
// speed with ramps at both ends.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "arcsym/types.hpp"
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

/// How a polyline (APT-CL) is timed.
struct Timing {
  double speed = 0.01;  ///< travel speed along the path [m/s]
  double ramp_s = 0.5;  ///< cosine speed ramp at the start and at the end [s]
  /// A tool-axis turn of 1 rad takes as long as this much travel: a pure reorientation at one
  /// point still takes time, and the axis turns at most speed / radius [rad/s].
  double reorient_radius_m = 0.05;
};

/// Samples at t0, t0 + dt, ... up to the last point (which is always included): p linear,
/// q along the great circle between the neighbouring points.
std::vector<PathPoint> resample(const std::vector<TimedPoint>& points, double dt);

/// Samples every dt along a polyline travelled at timing.speed with cosine ramps of
/// timing.ramp_s at both ends (the speed is lowered when the path is too short for them).
std::vector<PathPoint> sample_polyline(const std::vector<PathPoint>& vertices, const Timing& timing,
                                       double dt);

struct LoadedPath {
  std::vector<PathPoint> samples;  ///< one per cycle
  std::string description;         ///< "file.csv (CSV, 1200 rows)" for reports
};

/// A path file by its extension: .csv is `t,px,py,pz,qx,qy,qz`, anything else APT-CL.
/// Throws std::runtime_error "FILE:LINE: reason" on a bad file.
LoadedPath load_path_file(const std::string& file, double dt, const Timing& timing);

/// Great-circle step from a towards b by the fraction f (unit vectors, not antiparallel).
arcsym::Vec3 turn_axis(const arcsym::Vec3& a, const arcsym::Vec3& b, double f);

/// The samples as a WeldPath for the offline simulation: frames completed by parallel
/// transport, twists by forward difference. Closed when the last sample repeats the first; its
/// period then excludes that repeat, so turns chain sample for sample.
std::unique_ptr<WeldPath> make_sampled_path(const std::vector<PathPoint>& samples, double dt,
                                            const std::string& name);

}  // namespace weldpath
