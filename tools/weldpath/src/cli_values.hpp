// Parsing of the comma-separated numeric values the command line takes (theta lists, placement).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "arcsym/kinematics/types.hpp"

namespace weldpath {

/// "a,b,c" -> {a, b, c}; throws std::runtime_error naming `what` on a bad or non-finite number
/// or a wrong count.
std::vector<double> parse_numbers(const std::string& text, std::size_t count,
                                  const std::string& what);

arcsym::Vec6 parse_vec6(const std::string& text, const std::string& what);

/// The part frame in the base frame: origin (x, y, z) [m], R = Rz(yaw) Ry(pitch) Rx(roll) [rad].
arcsym::Pose placement_from_values(double x, double y, double z, double yaw, double roll = 0.0,
                                   double pitch = 0.0);

/// "x,y,z,yaw" or "x,y,z,yaw,roll,pitch" (metres, radians), see placement_from_values.
arcsym::Pose parse_placement(const std::string& text);

/// --placement's value: the numbers above, or a placement.json written by `weldpath place`
/// (its "placement" object, and its theta_Lambda, the mean-joint iteration's first guess that
/// puts every joint on the 2 pi branch the search judged).
struct PlacementArg {
  arcsym::Pose pose;
  std::array<double, 6> values{};  ///< x, y, z [m], yaw, roll, pitch [rad] as given
  std::optional<arcsym::Vec6> theta_lambda;
};
PlacementArg parse_placement_arg(const std::string& text);

}  // namespace weldpath
