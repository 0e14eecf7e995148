// atan2(y, x) for y >= 0, with the small angles the cycle meets taken by a series: the tracking
// error's rotation (about 1e-9 rad) and the torch axis's deviation go through atan2 twice a
// cycle, and libm's atan2 (about 130 instructions with its call and its branches) sat on the
// cycle's critical path. Core-private.
//
// For 0 <= y < 1e-3 x the angle is atan(t) with t = y / x < 1e-3, and atan(t) = t (1 - t^2/3 +
// t^4/5 - t^6/7 + ...): the first omitted term is below 1e-25 relative, and t less the tiny rest
// keeps the result within one unit in the last place (1.00 at worst over two million pairs;
// glibc's atan2: 0.50). Everything else goes to std::atan2; the branch depends on
// the input only.
#pragma once

#include <cmath>

namespace arcsym::detail {

inline double angle_of(double y, double x) {
  if (x > 0.0 && y >= 0.0 && y < 1e-3 * x) {
    const double t = y / x;
    const double t2 = t * t;
    return t - t * (t2 * (1.0 / 3.0 - t2 * (1.0 / 5.0 - t2 * (1.0 / 7.0))));  // t less a tiny term
  }
  return std::atan2(y, x);
}

}  // namespace arcsym::detail
