#include "arcsym/tools/node_list.hpp"

#include <charconv>
#include <stdexcept>

namespace arcsym::tools {

namespace {

int parse_id(const std::string& item, const std::string& part, int max_id) {
  int v = 0;
  const char* end = part.data() + part.size();
  const auto [ptr, ec] = std::from_chars(part.data(), end, v);
  if (part.empty() || ec != std::errc{} || ptr != end)
    throw std::invalid_argument("'" + item + "' is not a node id or a range a-b");
  if (v < 1 || v > max_id)
    throw std::invalid_argument("node ids are 1.." + std::to_string(max_id) + " (got " +
                                std::to_string(v) + ")");
  return v;
}

}  // namespace

std::vector<std::uint8_t> parse_node_list(const std::string& text, int max_id) {
  std::vector<std::uint8_t> out;
  std::size_t pos = 0;
  while (true) {
    const std::size_t comma = text.find(',', pos);
    const std::string item =
        text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    const std::size_t dash = item.find('-');
    const int a = parse_id(item, item.substr(0, dash), max_id);
    const int b = dash == std::string::npos ? a : parse_id(item, item.substr(dash + 1), max_id);
    if (b < a) throw std::invalid_argument("'" + item + "': a range a-b needs a <= b");
    for (int i = a; i <= b; ++i) out.push_back(static_cast<std::uint8_t>(i));
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  return out;
}

std::uint8_t axis_mask(const std::vector<std::uint8_t>& nodes) {
  std::uint8_t m = 0;
  for (std::uint8_t n : nodes) m |= static_cast<std::uint8_t>(1u << (n - 1));
  return m;
}

}  // namespace arcsym::tools
