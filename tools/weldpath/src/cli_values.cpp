#include "cli_values.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace weldpath {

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
      throw std::runtime_error(what + ": '" + std::string(p, comma) + "' is not a finite number");
    out.push_back(v);
    p = comma + 1;
  }
  if (out.size() != count)
    throw std::runtime_error(what + ": expected " + std::to_string(count) +
                             " comma-separated numbers, got " + std::to_string(out.size()));
  return out;
}

arcsym::Vec6 parse_vec6(const std::string& text, const std::string& what) {
  const std::vector<double> v = parse_numbers(text, 6, what);
  arcsym::Vec6 out;
  for (int i = 0; i < 6; ++i) out(i) = v[i];
  return out;
}

arcsym::Pose parse_placement(const std::string& text) {
  const std::vector<double> v = parse_numbers(text, 4, "--placement x,y,z,yaw");
  arcsym::Pose p;
  p.p = arcsym::Vec3(v[0], v[1], v[2]);
  p.R = Eigen::AngleAxisd(v[3], arcsym::Vec3::UnitZ()).toRotationMatrix();
  return p;
}

}  // namespace weldpath
