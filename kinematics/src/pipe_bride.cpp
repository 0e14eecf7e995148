#include "eigen_checked.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "arcsym/kinematics/pipe_bride.hpp"

namespace arcsym {

Mat3 pipe_bride_rotation(const PipeBride& path, double t) {
  const double w = 2.0 * std::numbers::pi / path.period_s;
  const double a = 0.5 * std::numbers::pi + w * t;
  const double ca = std::cos(a), sa = std::sin(a);
  const double cb = std::cos(path.beta), sb = std::sin(path.beta);
  Mat3 R;
  R << ca, -sa * cb, sa * sb,  //
      sa, ca * cb, -ca * sb,   // the paper prints ca * cb in (2,3): a typo
      0.0, sb, cb;
  return R;
}

PathSample pipe_bride_sample(const PipeBride& path, double t) {
  const double w = 2.0 * std::numbers::pi / path.period_s;
  const double c = std::cos(w * t), s = std::sin(w * t);
  PathSample out;
  out.pose.R = pipe_bride_rotation(path, t);
  out.pose.p = path.center + Vec3(path.radius_m * c, path.radius_m * s, 0.0);
  out.twist << 0.0, 0.0, w, -path.radius_m * w * s, path.radius_m * w * c, 0.0;
  return out;
}

double pipe_bride_run_duration(const PipeBrideRun& run) {
  return run.turns * run.path.period_s + run.ramp_s;
}

PathSample pipe_bride_run_sample(const PipeBrideRun& run, double t) {
  const double r = run.ramp_s;
  const double length = run.turns * run.path.period_s;  // tau at the end
  const double total = length + r;
  const double pi = std::numbers::pi;
  t = std::clamp(t, 0.0, total);
  // Distance covered by the cosine ramp after time u in [0, r]: u/2 - r/(2 pi) sin(pi u / r).
  auto ramp_distance = [r, pi](double u) {
    return 0.5 * u - r / (2.0 * pi) * std::sin(pi * u / r);
  };
  auto ramp_speed = [r, pi](double u) { return 0.5 - 0.5 * std::cos(pi * u / r); };
  double tau = 0.0, sigma = 1.0;
  if (r <= 0.0) {
    tau = t;
  } else if (t < r) {
    tau = ramp_distance(t);
    sigma = ramp_speed(t);
  } else if (t > total - r) {
    tau = length - ramp_distance(total - t);
    sigma = ramp_speed(total - t);
  } else {
    tau = t - 0.5 * r;
  }
  PathSample s = pipe_bride_sample(run.path, tau);
  s.twist *= sigma;
  return s;
}

}  // namespace arcsym
