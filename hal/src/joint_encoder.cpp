#include "arcsym/hal/joint_encoder.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace arcsym::hal {

double counts_per_radian(const JointEncoder& e) {
  return e.counts_per_motor_rev * e.gear_ratio / (2.0 * std::numbers::pi);
}

bool valid(const JointEncoder& e) {
  return e.counts_per_motor_rev > 0.0 && e.gear_ratio > 0.0 && std::isfinite(e.gear_ratio) &&
         std::isfinite(e.counts_per_motor_rev) && (e.direction == 1 || e.direction == -1);
}

CountResult joint_to_counts(const JointEncoder& e, double theta_rad) {
  const double c =
      static_cast<double>(e.offset_counts) + e.direction * theta_rad * counts_per_radian(e);
  if (!std::isfinite(c)) return {0, false};
  const double r = std::nearbyint(c);
  constexpr double lo = std::numeric_limits<std::int32_t>::min();
  constexpr double hi = std::numeric_limits<std::int32_t>::max();
  if (r < lo) return {std::numeric_limits<std::int32_t>::min(), false};
  if (r > hi) return {std::numeric_limits<std::int32_t>::max(), false};
  return {static_cast<std::int32_t>(r), true};
}

double counts_to_joint(const JointEncoder& e, std::int32_t counts) {
  const double d = static_cast<double>(counts) - static_cast<double>(e.offset_counts);
  return e.direction * d / counts_per_radian(e);
}

std::array<JointEncoder, kAxes> puma560_encoders() {
  constexpr double ratios[kAxes] = {62.61, 107.82, 53.71, 76.04, 71.92, 76.69};
  std::array<JointEncoder, kAxes> out{};
  for (std::size_t i = 0; i < kAxes; ++i) {
    out[i].gear_ratio = ratios[i];
    out[i].direction = (i == 2) ? -1 : 1;
  }
  return out;
}

}  // namespace arcsym::hal
