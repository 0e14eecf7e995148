// Included first by every core translation unit. EIGEN_NO_MALLOC (set by CMake) makes Eigen call
// eigen_assert before any heap use; Eigen's default eigen_assert is assert(), which NDEBUG removes
// in release builds. This keeps it live: a heap request in the core traps in every build.
#pragma once

#ifndef EIGEN_NO_MALLOC
#error "the kinematics core must be built with EIGEN_NO_MALLOC"
#endif

#define eigen_assert(x) \
  do {                  \
    if (!(x)) {         \
      __builtin_trap(); \
    }                   \
  } while (false)

#include <Eigen/Core>
