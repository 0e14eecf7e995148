#include "eigen_checked.hpp"

#include <cmath>
#include <numbers>

#include "arcsym/pipe_bride.hpp"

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

}  // namespace arcsym
