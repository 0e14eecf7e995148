// Smooth paths through exported points, retimed from rest to rest. A CSV or APT-CL file gives
// points (tip p, tool axis q) at nominal times; between them the tip follows a natural cubic
// spline (C2: no velocity or acceleration step at a knot) and the tool axis a spline in an
// axis-angle chart (each axis as a rotation vector from the points' mean axis, so two points
// on a great circle through it turn by SLERP at a constant rate). The nominal time runs at a
// rate that ramps from rest and back to rest (cosine ramps), so the robot neither starts nor
// stops with a velocity step. check, simulate and send all sample paths through here.
#pragma once

#include <string>
#include <vector>

#include "path_files.hpp"

namespace weldpath {

/// A natural cubic spline through (x_i, y_i) for each of `dims` values per knot.
class CubicSpline {
 public:
  CubicSpline() = default;
  /// x strictly increasing (at least two knots); y[i] holds dims values at x[i].
  CubicSpline(std::vector<double> x, const std::vector<std::vector<double>>& y);
  /// The values (and first derivatives when d is given) at x, clamped to the knots' range.
  void eval(double x, double* v, double* d = nullptr) const;
  int dims() const { return dims_; }
  double front() const { return x_.front(); }
  double back() const { return x_.back(); }

 private:
  std::vector<double> x_;
  std::vector<std::vector<double>> y_, m_;  ///< values and second derivatives per knot
  int dims_ = 0;
};

/// Unit vectors as rotation vectors from a reference axis (the azimuthal equidistant chart):
/// log() maps an axis to 2-D, exp() back. Good for axes within 150 degrees of the reference.
struct AxisChart {
  arcsym::Vec3 ref = arcsym::Vec3::UnitZ(), e1 = arcsym::Vec3::UnitX(), e2 = arcsym::Vec3::UnitY();
  /// Reference: the normalised mean of the axes (the first axis when they cancel).
  static AxisChart around(const std::vector<arcsym::Vec3>& axes);
  void log(const arcsym::Vec3& q, double* v) const;
  arcsym::Vec3 exp(const double* v) const;
  /// Largest angle of the axes from the reference [rad].
  double widest(const std::vector<arcsym::Vec3>& axes) const;
};

struct Knot {
  double tau = 0.0;  ///< nominal time [s]
  PathPoint point;
};

/// The C2 path through the knots (tau strictly increasing after repeats are merged).
class SmoothPath {
 public:
  /// Throws std::runtime_error when the axes spread beyond the chart (150 degrees).
  explicit SmoothPath(std::vector<Knot> knots);
  PathPoint at(double tau) const;
  double duration() const { return duration_; }

 private:
  CubicSpline spline_;  ///< px, py, pz, axis chart v1, v2
  AxisChart chart_;
  double duration_ = 0.0;
  PathPoint only_;  ///< a single-point path
  bool single_ = false;
};

/// Nominal time against run time: tau rises at a rate that ramps from 0 to `rate` over ramp_s
/// (1 - cos), holds, and falls back to 0 over ramp_s at the end. The rate is 1 unless the path
/// is shorter than one ramp (then nominal / ramp).
struct TimeLaw {
  double nominal = 0.0;  ///< nominal duration [s]
  double ramp = 0.0;     ///< each ramp [s]
  double rate = 1.0;
  double total = 0.0;  ///< run duration: ramp + nominal / rate [s]
  static TimeLaw make(double nominal_s, double ramp_s);
  double tau(double t) const;
  /// The rate's fraction of full speed at t, in [0, 1] (0 at rest at both ends).
  double speed_fraction(double t) const;
  /// Whether run time t lies in the start or end ramp.
  bool in_ramp(double t) const { return ramp > 0.0 && (t < ramp || t > total - ramp); }
};

/// The longest one path may run [s]: an hour, ~900k samples at weldctl's 4 ms cycle (~43 MB).
/// The intake streams any length; the bound stops a file read in the wrong units (metres as
/// millimetres, a time column in ms) or a mistyped speed from filling memory before it is judged.
inline constexpr double kMaxPathSeconds = 3600.0;

/// Throws std::runtime_error ("<what> would run N s; one path may run at most 3600 s: ...")
/// unless 0 <= seconds <= kMaxPathSeconds (a NaN or an infinity is refused too).
void check_path_duration(double seconds, const std::string& what);

/// Samples every dt from t = 0 to the end (the last sample is the path's end exactly).
/// Throws std::runtime_error when law.total exceeds kMaxPathSeconds.
std::vector<PathPoint> sample_retimed(const SmoothPath& path, const TimeLaw& law, double dt);

/// The knots of a CSV file's rows (nominal time from the first row's time).
std::vector<Knot> knots_from_timed(const std::vector<TimedPoint>& rows);

/// The knots of a polyline travelled at timing.speed (a tool-axis turn counts as
/// timing.reorient_radius_m of travel per radian).
std::vector<Knot> knots_from_polyline(const std::vector<PathPoint>& vertices, const Timing& timing);

}  // namespace weldpath
