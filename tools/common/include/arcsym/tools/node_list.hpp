/// \file
/// Node lists as the tools' --nodes options take them: "1-3,5" is nodes 1, 2, 3 and 5.
/// Start-up code of command-line tools: it allocates and throws std::invalid_argument.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace arcsym::tools {

/// The node ids of text (comma-separated ids and inclusive ranges a-b), in the order given;
/// throws std::invalid_argument naming the item when one is not a number or lies outside
/// 1..max_id.
std::vector<std::uint8_t> parse_node_list(const std::string& text, int max_id);

/// The axis mask of node ids 1..6: bit i set for node i + 1.
std::uint8_t axis_mask(const std::vector<std::uint8_t>& nodes);

}  // namespace arcsym::tools
