#include "path_files.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "aptcl_path.hpp"
#include "arcsym/path_sample.hpp"
#include "csv_path.hpp"

namespace weldpath {

using arcsym::Vec3;

Vec3 turn_axis(const Vec3& a, const Vec3& b, double f) {
  const double angle = std::atan2(a.cross(b).norm(), a.dot(b));
  if (angle < 1e-12) return a;
  const Vec3 v = (std::sin((1.0 - f) * angle) * a + std::sin(f * angle) * b) / std::sin(angle);
  return v.normalized();
}

std::vector<PathPoint> resample(const std::vector<TimedPoint>& pts, double dt) {
  std::vector<PathPoint> out;
  if (pts.empty()) return out;
  const double t0 = pts.front().t, t1 = pts.back().t;
  const auto n = static_cast<std::size_t>(std::floor((t1 - t0) / dt + 1e-9));
  out.reserve(n + 2);
  std::size_t seg = 0;
  for (std::size_t k = 0; k <= n; ++k) {
    const double t = t0 + static_cast<double>(k) * dt;
    while (seg + 2 < pts.size() && pts[seg + 1].t <= t) ++seg;
    const TimedPoint& a = pts[seg];
    const TimedPoint& b = pts[std::min(seg + 1, pts.size() - 1)];
    const double f = b.t > a.t ? std::clamp((t - a.t) / (b.t - a.t), 0.0, 1.0) : 0.0;
    out.push_back({a.point.p + f * (b.point.p - a.point.p), turn_axis(a.point.q, b.point.q, f)});
  }
  // The file's last point ends the path even when the cycle does not divide its duration.
  if (t1 - (t0 + static_cast<double>(n) * dt) > 1e-9 * std::max(1.0, std::abs(t1)))
    out.push_back(pts.back().point);
  return out;
}

std::vector<PathPoint> sample_polyline(const std::vector<PathPoint>& v, const Timing& timing,
                                       double dt) {
  if (v.empty()) return {};
  if (!(timing.speed > 0.0) || !(timing.ramp_s >= 0.0) || !(dt > 0.0))
    throw std::runtime_error("travel speed and cycle must be > 0, ramps >= 0");
  // Parameter length of each segment: travel, or the axis turn at the reorientation radius.
  std::vector<double> cum(v.size(), 0.0);
  for (std::size_t i = 1; i < v.size(); ++i) {
    const double travel = (v[i].p - v[i - 1].p).norm();
    const double turn = std::atan2(v[i - 1].q.cross(v[i].q).norm(), v[i - 1].q.dot(v[i].q));
    cum[i] = cum[i - 1] + std::max(travel, timing.reorient_radius_m * turn);
  }
  const double L = cum.back();
  if (L <= 0.0) return {v.front()};
  const double r = timing.ramp_s;
  const double speed = r > 0.0 ? std::min(timing.speed, L / r) : timing.speed;
  const double T = r + L / speed;  // two ramps of r cover r * speed, like one r at full speed
  const double pi = std::numbers::pi;
  auto ramp = [&](double u) { return speed * (0.5 * u - r / (2.0 * pi) * std::sin(pi * u / r)); };
  auto s_at = [&](double t) {
    if (r <= 0.0) return speed * t;
    if (t < r) return ramp(t);
    if (t > T - r) return L - ramp(T - t);
    return speed * (t - 0.5 * r);
  };
  const auto n = static_cast<std::size_t>(std::ceil(T / dt - 1e-9));
  std::vector<PathPoint> out;
  out.reserve(n + 1);
  std::size_t seg = 0;
  for (std::size_t k = 0; k <= n; ++k) {
    const double s = k == n ? L : std::clamp(s_at(static_cast<double>(k) * dt), 0.0, L);
    while (seg + 2 < v.size() && cum[seg + 1] <= s) ++seg;
    const double len = cum[seg + 1] - cum[seg];
    const double f = len > 0.0 ? std::clamp((s - cum[seg]) / len, 0.0, 1.0) : 1.0;
    out.push_back({v[seg].p + f * (v[seg + 1].p - v[seg].p), turn_axis(v[seg].q, v[seg + 1].q, f)});
  }
  return out;
}

LoadedPath load_path_file(const std::string& file, double dt, const Timing& timing) {
  LoadedPath out;
  const bool csv = file.size() >= 4 && file.compare(file.size() - 4, 4, ".csv") == 0;
  if (csv) {
    const std::vector<TimedPoint> rows = read_csv_path(file);
    out.samples = resample(rows, dt);
    char text[96];
    std::snprintf(text, sizeof text, " (CSV, %zu rows over %g s)", rows.size(),
                  rows.back().t - rows.front().t);
    out.description = file + text;
  } else {
    const AptPath apt = read_aptcl(file);
    out.samples = sample_polyline(apt.points, timing, dt);
    char text[128];
    std::snprintf(text, sizeof text, " (APT-CL, %zu GOTO points in %s, %g mm/s, ramps %g s)",
                  apt.points.size(), apt.units.c_str(), timing.speed * 1e3, timing.ramp_s);
    out.description = file + text;
  }
  return out;
}

namespace {

class SampledPath final : public WeldPath {
 public:
  SampledPath(const std::vector<PathPoint>& pts, double dt, std::string name)
      : dt_(dt), name_(std::move(name)) {
    const bool closed = pts.size() > 2 && (pts.back().p - pts.front().p).norm() < 1e-6 &&
                        (pts.back().q - pts.front().q).norm() < 1e-6;
    const std::size_t n = closed ? pts.size() - 1 : pts.size();
    closed_ = closed;
    frames_.resize(n);
    Vec3 x = Vec3::UnitX();
    for (std::size_t k = 0; k < n; ++k) {
      frames_[k].pose.R = arcsym::frame_about_axis(pts[k].q, x);
      frames_[k].pose.p = pts[k].p;
      x = frames_[k].pose.R.col(0);
    }
    for (std::size_t k = 0; k + 1 < n; ++k)
      frames_[k].twist = arcsym::twist_between(frames_[k].pose, frames_[k + 1].pose, dt);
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
                                            const std::string& name) {
  if (samples.empty()) throw std::runtime_error(name + ": no samples");
  return std::make_unique<SampledPath>(samples, dt, name);
}

}  // namespace weldpath
