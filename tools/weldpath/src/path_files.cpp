#include "path_files.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "aptcl_path.hpp"
#include "arcsym/kinematics/path_sample.hpp"
#include "csv_path.hpp"
#include "path_interpolation.hpp"

namespace weldpath {

using arcsym::Vec3;

Timing file_timing(double speed, double ramp_s_arg, bool retime) {
  Timing t;
  t.speed = speed;
  t.ramp_s = ramp_s_arg >= 0.0 ? ramp_s_arg : 0.5;
  t.retime = retime;
  return t;
}

namespace {

/// The time law of a file's path of nominal duration `nominal` [s]. A ramp from rest covers half
/// its length of the path's own time, so two ramps fit in a path of at least one ramp's
/// duration; a shorter path would run slowed throughout (TimeLaw's rate < 1), its own timing
/// (CSV) or speed (APT-CL) kept nowhere. That is refused unless timing.retime, and then said.
TimeLaw file_time_law(double nominal, const Timing& timing, const std::string& file,
                      const std::string& timed_by, const char* kept, LoadedPath& out) {
  const TimeLaw law = TimeLaw::make(nominal, timing.ramp_s);
  out.file_s = nominal;
  if (!(nominal > 0.0) || nominal >= timing.ramp_s) return law;
  char text[600];
  if (!timing.retime) {
    std::snprintf(text, sizeof text,
                  "the path lasts %.3g s %s, shorter than its ramps: a %g s ramp from rest "
                  "and one to rest take %g s of a path between them, so they would stretch this "
                  "one to %.3g s and keep its %s nowhere. Give --ramp-s %.3g or less to keep "
                  "its %s, or --retime to run it slowed down to %.3g s",
                  nominal, timed_by.c_str(), timing.ramp_s, timing.ramp_s, law.total, kept, nominal,
                  kept, law.total);
    throw std::runtime_error(file + ": " + text);  // the file's name whatever its length
  }
  std::snprintf(text, sizeof text,
                "retimed (--retime): the path's %.3g s run over %.3g s, at most %.3g %% of its "
                "speed, so that its %g s ramps fit",
                nominal, law.total, 100.0 * law.rate, timing.ramp_s);
  out.retimed = text;
  return law;
}

}  // namespace

LoadedPath load_path_file(const std::string& file, double dt, const Timing& timing) {
  LoadedPath out;
  out.ramp_s = timing.ramp_s;
  const bool csv = file.size() >= 4 && file.compare(file.size() - 4, 4, ".csv") == 0;
  if (csv) {
    const std::vector<TimedPoint> rows = read_csv_path(file);
    const TimeLaw law = file_time_law(rows.back().t - rows.front().t, timing, file,
                                      "by its time column", "timing", out);
    check_path_duration(law.total, file + ": the path");
    out.samples = sample_retimed(SmoothPath(knots_from_timed(rows)), law, dt);
    out.duration_s = law.total;
    char text[128];
    std::snprintf(text, sizeof text, " (CSV, %zu rows over %g s, ramps %g s%s)", rows.size(),
                  rows.back().t - rows.front().t, timing.ramp_s,
                  out.retimed.empty() ? "" : ", retimed");
    out.description = file + text;
  } else {
    const AptPath apt = read_aptcl(file);
    const std::vector<Knot> knots = knots_from_polyline(apt.points, timing);
    char speed[64];
    std::snprintf(speed, sizeof speed, "at %g mm/s", timing.speed * 1e3);
    const TimeLaw law = file_time_law(knots.back().tau, timing, file, speed, "speed", out);
    check_path_duration(law.total, file + ": the path");
    out.samples = sample_retimed(SmoothPath(knots), law, dt);
    out.duration_s = law.total;
    char text[128];
    std::snprintf(text, sizeof text, " (APT-CL, %zu GOTO points in %s, %g mm/s, ramps %g s%s)",
                  apt.points.size(), apt.units.c_str(), timing.speed * 1e3, timing.ramp_s,
                  out.retimed.empty() ? "" : ", retimed");
    out.description = file + text;
  }
  return out;
}

namespace {

class SampledPath final : public WeldPath {
 public:
  SampledPath(const std::vector<PathPoint>& pts, double dt, std::string name, const Vec3& first_x,
              bool may_close)
      : dt_(dt), name_(std::move(name)) {
    const bool closed = may_close && pts.size() > 2 &&
                        (pts.back().p - pts.front().p).norm() < 1e-6 &&
                        (pts.back().q - pts.front().q).norm() < 1e-6;
    const std::size_t n = closed ? pts.size() - 1 : pts.size();
    closed_ = closed;
    frames_.resize(n);
    arcsym::FrameStream stream;
    stream.x_hint = first_x;
    for (std::size_t k = 0; k < n; ++k)
      arcsym::push_frame(stream, arcsym::complete_frame(stream, pts[k].p, pts[k].q), dt,
                         frames_[k == 0 ? 0 : k - 1]);
    if (n > 0) arcsym::finish_frames(stream, frames_[n - 1]);
    // A closed path's last sample leads on to its first.
    if (closed && n > 1)
      frames_[n - 1].twist = arcsym::twist_between(frames_[n - 1].pose, frames_[0].pose, dt);
  }
  arcsym::PathSample sample(double t) const override {
    const auto n = static_cast<long>(frames_.size());
    long k = std::lround(t / dt_);
    k = closed_ ? ((k % n) + n) % n : std::clamp(k, 0L, n - 1);
    return frames_[static_cast<std::size_t>(k)];
  }
  double duration() const override { return static_cast<double>(frames_.size()) * dt_; }
  bool closed() const override { return closed_; }
  std::string name() const override { return name_; }

 private:
  std::vector<arcsym::PathSample> frames_;
  double dt_;
  bool closed_ = false;
  std::string name_;
};

}  // namespace

std::unique_ptr<WeldPath> make_sampled_path(const std::vector<PathPoint>& samples, double dt,
                                            const std::string& name, const Vec3& first_x,
                                            bool may_close) {
  if (samples.empty()) throw std::runtime_error(name + ": no samples");
  return std::make_unique<SampledPath>(samples, dt, name, first_x, may_close);
}

}  // namespace weldpath
