/// \file
/// Comma-separated numbers as the tools' options take them ("0.1,-0.5,1.2"): joint angles, a
/// placement, bounds. Start-up code of command-line tools: it allocates and throws.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace arcsym::tools {

/// "a,b,c" -> {a, b, c}, exactly count finite numbers; throws std::invalid_argument naming
/// `what` and the item on a bad or non-finite number, or the counts on a wrong count.
std::vector<double> parse_numbers(const std::string& text, std::size_t count,
                                  const std::string& what);

}  // namespace arcsym::tools
