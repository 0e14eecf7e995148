#include "path_interpolation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "arcsym/kinematics/angles.hpp"

namespace weldpath {

using arcsym::Vec3;

CubicSpline::CubicSpline(std::vector<double> x, const std::vector<std::vector<double>>& y)
    : x_(std::move(x)), y_(y) {
  const std::size_t n = x_.size();
  if (n < 2 || y_.size() != n) throw std::runtime_error("a spline needs two knots or more");
  dims_ = static_cast<int>(y_.front().size());
  m_.assign(n, std::vector<double>(static_cast<std::size_t>(dims_), 0.0));
  if (n == 2) return;  // a straight segment
  // The tridiagonal system for the inner second derivatives (natural ends: M = 0), solved by
  // the Thomas algorithm; the matrix is diagonally dominant, so no pivoting is needed.
  std::vector<double> diag(n, 0.0), upper(n, 0.0);
  std::vector<std::vector<double>> rhs(n, std::vector<double>(static_cast<std::size_t>(dims_)));
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double h0 = x_[i] - x_[i - 1], h1 = x_[i + 1] - x_[i];
    diag[i] = 2.0 * (h0 + h1);
    upper[i] = h1;
    for (int d = 0; d < dims_; ++d) {
      const auto k = static_cast<std::size_t>(d);
      rhs[i][k] = 6.0 * ((y_[i + 1][k] - y_[i][k]) / h1 - (y_[i][k] - y_[i - 1][k]) / h0);
    }
    if (i > 1) {
      const double lower = h0;
      const double f = lower / diag[i - 1];
      diag[i] -= f * upper[i - 1];
      for (int d = 0; d < dims_; ++d) {
        const auto k = static_cast<std::size_t>(d);
        rhs[i][k] -= f * rhs[i - 1][k];
      }
    }
  }
  for (std::size_t i = n - 2; i >= 1; --i) {
    for (int d = 0; d < dims_; ++d) {
      const auto k = static_cast<std::size_t>(d);
      m_[i][k] = (rhs[i][k] - upper[i] * m_[i + 1][k]) / diag[i];
    }
    if (i == 1) break;
  }
}

void CubicSpline::eval(double x, double* v, double* d) const {
  x = std::clamp(x, x_.front(), x_.back());
  const auto it = std::upper_bound(x_.begin(), x_.end(), x);
  std::size_t i = static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - x_.begin() - 1, 0));
  i = std::min(i, x_.size() - 2);
  const double h = x_[i + 1] - x_[i];
  const double a = (x_[i + 1] - x) / h, b = (x - x_[i]) / h;
  for (int k = 0; k < dims_; ++k) {
    const auto j = static_cast<std::size_t>(k);
    const double y0 = y_[i][j], y1 = y_[i + 1][j], m0 = m_[i][j], m1 = m_[i + 1][j];
    v[k] = a * y0 + b * y1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0;
    if (d) d[k] = (y1 - y0) / h + ((1.0 - 3.0 * a * a) * m0 + (3.0 * b * b - 1.0) * m1) * h / 6.0;
  }
}

AxisChart AxisChart::around(const std::vector<Vec3>& axes) {
  AxisChart c;
  Vec3 sum = Vec3::Zero();
  for (const Vec3& q : axes) sum += q;
  c.ref = sum.norm() > 1e-6 * static_cast<double>(axes.size()) ? sum.normalized()
                                                               : axes.front().normalized();
  // Any pair of unit vectors orthogonal to ref (and to each other).
  const Vec3 seed = std::abs(c.ref.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  c.e1 = (seed - seed.dot(c.ref) * c.ref).normalized();
  c.e2 = c.ref.cross(c.e1);
  return c;
}

void AxisChart::log(const Vec3& q, double* v) const {
  const Vec3 side = q - q.dot(ref) * ref;
  const double angle = std::atan2(side.norm(), q.dot(ref));
  if (side.norm() < 1e-15) {
    v[0] = v[1] = 0.0;
    return;
  }
  const Vec3 dir = side.normalized();
  v[0] = angle * dir.dot(e1);
  v[1] = angle * dir.dot(e2);
}

Vec3 AxisChart::exp(const double* v) const {
  const double angle = std::hypot(v[0], v[1]);
  if (angle < 1e-15) return ref;
  const Vec3 dir = (v[0] * e1 + v[1] * e2) / angle;
  return (std::cos(angle) * ref + std::sin(angle) * dir).normalized();
}

double AxisChart::widest(const std::vector<Vec3>& axes) const {
  double w = 0.0;
  for (const Vec3& q : axes) w = std::max(w, std::atan2(q.cross(ref).norm(), q.dot(ref)));
  return w;
}

SmoothPath::SmoothPath(std::vector<Knot> knots) {
  if (knots.empty()) throw std::runtime_error("a path needs at least one point");
  // Repeated points (no travel, no turn) would give zero-length spline segments: keep the first.
  std::vector<Knot> k;
  for (const Knot& n : knots)
    if (k.empty() || n.tau > k.back().tau + 1e-12) k.push_back(n);
  if (k.size() == 1) {
    single_ = true;
    only_ = k.front().point;
    return;
  }
  std::vector<Vec3> axes;
  for (const Knot& n : k) axes.push_back(n.point.q);
  chart_ = AxisChart::around(axes);
  if (chart_.widest(axes) > arcsym::deg_to_rad(150.0))
    throw std::runtime_error(
        "the tool axis turns more than 150 degrees from its mean direction: split the path");
  std::vector<double> x;
  std::vector<std::vector<double>> y;
  for (const Knot& n : k) {
    double v[2];
    chart_.log(n.point.q, v);
    x.push_back(n.tau - k.front().tau);
    y.push_back({n.point.p.x(), n.point.p.y(), n.point.p.z(), v[0], v[1]});
  }
  duration_ = x.back();
  spline_ = CubicSpline(std::move(x), y);
}

PathPoint SmoothPath::at(double tau) const {
  if (single_) return only_;
  double v[5];
  spline_.eval(tau, v);
  return {Vec3(v[0], v[1], v[2]), chart_.exp(v + 3)};
}

TimeLaw TimeLaw::make(double nominal_s, double ramp_s) {
  if (!(nominal_s >= 0.0) || !(ramp_s >= 0.0)) throw std::runtime_error("durations must be >= 0");
  TimeLaw l;
  l.nominal = nominal_s;
  l.ramp = ramp_s;
  l.rate = ramp_s > 0.0 && nominal_s < ramp_s ? nominal_s / ramp_s : 1.0;
  l.total = nominal_s <= 0.0 ? 0.0 : ramp_s + nominal_s / l.rate;
  return l;
}

double TimeLaw::tau(double t) const {
  if (total <= 0.0) return 0.0;
  t = std::clamp(t, 0.0, total);
  const double r = ramp;
  if (r <= 0.0) return rate * t;
  const double pi = std::numbers::pi;
  // Integral of rate * (1 - cos(pi u / r)) / 2 from 0 to u.
  auto ramped = [&](double u) { return rate * (0.5 * u - r / (2.0 * pi) * std::sin(pi * u / r)); };
  if (t < r) return ramped(t);
  if (t > total - r) return nominal - ramped(total - t);
  return rate * (t - 0.5 * r);
}

double TimeLaw::speed_fraction(double t) const {
  if (total <= 0.0 || t <= 0.0 || t >= total) return 0.0;
  const double r = ramp;
  if (r <= 0.0) return 1.0;
  const double pi = std::numbers::pi;
  if (t < r) return 0.5 * (1.0 - std::cos(pi * t / r));
  if (t > total - r) return 0.5 * (1.0 - std::cos(pi * (total - t) / r));
  return 1.0;
}

void check_path_duration(double seconds, const std::string& what) {
  if (seconds >= 0.0 && seconds <= kMaxPathSeconds) return;
  char text[200];
  std::snprintf(text, sizeof text,
                "%s would run %.4g s; one path may run at most %g s: check the units and the "
                "speeds, or split it into several paths",
                what.c_str(), seconds, kMaxPathSeconds);
  throw std::runtime_error(text);
}

std::vector<PathPoint> sample_retimed(const SmoothPath& path, const TimeLaw& law, double dt) {
  if (!(dt > 0.0)) throw std::runtime_error("the cycle must be > 0");
  check_path_duration(law.total, "the path");
  const auto n = static_cast<std::size_t>(std::ceil(law.total / dt - 1e-9));
  std::vector<PathPoint> out;
  out.reserve(n + 1);
  for (std::size_t k = 0; k <= n; ++k)
    out.push_back(path.at(k == n ? law.nominal : law.tau(static_cast<double>(k) * dt)));
  return out;
}

std::vector<Knot> knots_from_timed(const std::vector<TimedPoint>& rows) {
  std::vector<Knot> k;
  k.reserve(rows.size());
  for (const TimedPoint& r : rows) k.push_back({r.t - rows.front().t, r.point});
  return k;
}

std::vector<Knot> knots_from_polyline(const std::vector<PathPoint>& v, const Timing& timing) {
  if (!(timing.speed > 0.0)) throw std::runtime_error("the travel speed must be > 0");
  std::vector<Knot> k;
  double cum = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i > 0) {
      const double travel = (v[i].p - v[i - 1].p).norm();
      const double turn = std::atan2(v[i - 1].q.cross(v[i].q).norm(), v[i - 1].q.dot(v[i].q));
      cum += std::max(travel, timing.reorient_radius_m * turn);
    }
    k.push_back({cum / timing.speed, v[i]});
  }
  return k;
}

}  // namespace weldpath
