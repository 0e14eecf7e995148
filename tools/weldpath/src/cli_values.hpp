// The numeric values weldpath's command line takes: theta lists, a placement as numbers or as
// the placement.json `weldpath place` wrote.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "arcsym/kinematics/types.hpp"
#include "arcsym/tools/number_list.hpp"

namespace weldpath {

/// "a,b,c" -> {a, b, c}: the tools' one reader of number lists (arcsym/tools/number_list.hpp).
using arcsym::tools::parse_numbers;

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
