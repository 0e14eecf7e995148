// Shared helpers of the kinematics tests: a deterministic random source and random joints.
#pragma once

#include <random>

#include "arcsym/kinematics/types.hpp"

namespace arcsym::test {

inline Vec7 random_joints(std::mt19937_64& rng, double span = 3.14159265358979) {
  std::uniform_real_distribution<double> u(-span, span);
  Vec7 q;
  for (int i = 0; i < 7; ++i) q(i) = u(rng);
  return q;
}

}  // namespace arcsym::test
