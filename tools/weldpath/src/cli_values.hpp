// Parsing of the comma-separated numeric values the command line takes (theta lists, placement).
#pragma once

#include <string>
#include <vector>

#include "arcsym/types.hpp"

namespace weldpath {

/// "a,b,c" -> {a, b, c}; throws std::runtime_error naming `what` on a bad or non-finite number
/// or a wrong count.
std::vector<double> parse_numbers(const std::string& text, std::size_t count, const std::string& what);

arcsym::Vec6 parse_vec6(const std::string& text, const std::string& what);

/// "x,y,z,yaw" (metres, radians): the part frame in the base frame, turned by yaw about z.
arcsym::Pose parse_placement(const std::string& text);

}  // namespace weldpath
