/// \file
/// Degrees and radians: the one place their conversion is written. Files and command lines give
/// angles in degrees where people write them so; everything inside is radians.
#pragma once

#include <numbers>

namespace arcsym {

/// Radians in one degree: an angle in degrees times this is the angle in radians.
inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;
/// Degrees in one radian: an angle in radians times this is the angle in degrees.
inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;

/// deg [deg] in radians.
constexpr double deg_to_rad(double deg) {
  return deg * kRadPerDeg;
}
/// rad [rad] in degrees.
constexpr double rad_to_deg(double rad) {
  return rad * kDegPerRad;
}

}  // namespace arcsym
