#include "eigen_checked.hpp"

#include <cmath>

#include "arcsym/dh_chain.hpp"

namespace arcsym {

Pose dh_transform(const DhRow& row, double theta) {
  const double q = theta + row.theta_offset;
  const double ct = std::cos(q), st = std::sin(q);
  const double ca = std::cos(row.alpha), sa = std::sin(row.alpha);
  Pose T;
  // Rz(q) * Rx(alpha); the translation Tz(b) * Tx(a) seen from F_{i-1} is [a ct, a st, b].
  T.R << ct, -st * ca, st * sa,  //
      st, ct * ca, -ct * sa,     //
      0.0, sa, ca;
  T.p << row.a * ct, row.a * st, row.b;
  return T;
}

}  // namespace arcsym
