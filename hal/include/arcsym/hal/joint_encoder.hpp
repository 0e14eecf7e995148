/// \file
/// Joint angle <-> drive position in encoder counts. The drive sees the motor: one joint
/// radian is counts_per_rev * gear_ratio / 2pi counts, shifted by the count at joint zero and
/// signed by the mounting direction. Pure functions; rounding is ties-to-even (nearbyint in
/// the default mode), the same on every IEEE-754 target.
/// Real time: nothing here allocates or throws, and every call is bounded.
#pragma once

#include <array>
#include <cstdint>

namespace arcsym::hal {

inline constexpr std::size_t kAxes = 6;  ///< Axes (robot joints with a drive) a bus drives.

/// How one joint's angle maps to its drive's position counts: counts = offset + direction * theta *
/// counts_per_motor_rev * gear_ratio / (2 pi).
struct JointEncoder {
  double counts_per_motor_rev = 16384.0;  ///< 4096-line encoder, x4 quadrature
  double gear_ratio = 1.0;                ///< motor revolutions per joint revolution
  std::int32_t offset_counts = 0;         ///< drive position when the joint is at 0 rad
  std::int8_t direction = 1;              ///< +1 or -1
};

/// Counts per joint radian (always positive for a valid configuration).
double counts_per_radian(const JointEncoder& e);

/// False for a zero/negative resolution or a direction other than +-1.
bool valid(const JointEncoder& e);

/// A joint angle as drive counts, and whether it fits.
struct CountResult {
  std::int32_t counts = 0;  ///< the counts (saturated when out of range)
  bool in_range = false;    ///< false: the angle maps outside int32 (counts saturated), or NaN
};

/// The drive counts of joint angle theta_rad [rad] (rounded to the nearest count).
CountResult joint_to_counts(const JointEncoder& e, double theta_rad);
/// The joint angle [rad] of a drive position in counts.
double counts_to_joint(const JointEncoder& e, std::int32_t counts);

/// Puma 560 defaults: the gear ratios of the six joints (motor turns per joint turn) with a
/// 4096-line encoder read x4. Joint 3's direction is reversed as on the real arm's wiring.
std::array<JointEncoder, kAxes> puma560_encoders();

}  // namespace arcsym::hal
