#include "csv_path.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <stdexcept>

namespace weldpath {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const auto comma = line.find(',', start);
    out.push_back(trim(line.substr(start, comma - start)));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

}  // namespace

std::vector<TimedPoint> read_csv_path(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file + ": cannot open");
  std::vector<TimedPoint> rows;
  std::string line;
  int number = 0;
  bool header = false;
  auto fail = [&](const std::string& why) {
    throw std::runtime_error(file + ":" + std::to_string(number) + ": " + why);
  };
  while (std::getline(in, line)) {
    ++number;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const std::vector<std::string> f = split(t);
    if (!header) {
      static const std::vector<std::string> expect = {"t", "px", "py", "pz", "qx", "qy", "qz"};
      if (f != expect) fail("header must be t,px,py,pz,qx,qy,qz, got '" + t + "'");
      header = true;
      continue;
    }
    if (f.size() != 7) fail("expected 7 values, got " + std::to_string(f.size()));
    double v[7];
    for (std::size_t i = 0; i < 7; ++i) {
      const char* b = f[i].data();
      const char* e = b + f[i].size();
      const auto [ptr, ec] = std::from_chars(b, e, v[i]);
      if (ec != std::errc() || ptr != e || !std::isfinite(v[i]))
        fail("'" + f[i] + "' is not a finite number");
    }
    TimedPoint p;
    p.t = v[0];
    p.point.p = arcsym::Vec3(v[1], v[2], v[3]);
    const arcsym::Vec3 q(v[4], v[5], v[6]);
    if (q.norm() < 1e-9) fail("tool axis (qx,qy,qz) has zero length");
    p.point.q = q.normalized();
    if (!rows.empty() && !(p.t > rows.back().t))
      fail("time " + f[0] + " does not increase (previous " + std::to_string(rows.back().t) + ")");
    rows.push_back(p);
  }
  if (!header) throw std::runtime_error(file + ": empty (no header t,px,py,pz,qx,qy,qz)");
  if (rows.empty()) throw std::runtime_error(file + ": no rows after the header");
  return rows;
}

}  // namespace weldpath
