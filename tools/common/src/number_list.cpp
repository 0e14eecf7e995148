#include "arcsym/tools/number_list.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>

namespace arcsym::tools {

std::vector<double> parse_numbers(const std::string& text, std::size_t count,
                                  const std::string& what) {
  std::vector<double> out;
  const char* p = text.data();
  const char* end = p + text.size();
  while (p <= end) {
    const char* comma = std::find(p, end, ',');
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(p, comma, v);
    if (ec != std::errc() || ptr != comma || !std::isfinite(v))
      throw std::invalid_argument(what + ": '" + std::string(p, comma) +
                                  "' is not a finite number");
    out.push_back(v);
    p = comma + 1;
  }
  if (out.size() != count)
    throw std::invalid_argument(what + ": expected " + std::to_string(count) +
                                " comma-separated numbers, got " + std::to_string(out.size()));
  return out;
}

}  // namespace arcsym::tools
