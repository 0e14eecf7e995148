#include "aptcl_path.hpp"

#include <algorithm>
#include <cctype>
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

std::string upper(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  return s;
}

/// "1.5, -2 ,3" -> numbers; false on anything else.
bool numbers(const std::string& text, std::vector<double>& out) {
  out.clear();
  std::size_t start = 0;
  for (;;) {
    const auto comma = text.find(',', start);
    const std::string f = trim(text.substr(start, comma - start));
    double v = 0.0;
    const char* b = f.data();
    const char* e = b + f.size();
    // from_chars takes no leading '+', which some CAM output writes.
    if (b != e && *b == '+') ++b;
    const auto [ptr, ec] = std::from_chars(b, e, v);
    if (f.empty() || ec != std::errc() || ptr != e || !std::isfinite(v)) return false;
    out.push_back(v);
    if (comma == std::string::npos) return true;
    start = comma + 1;
  }
}

}  // namespace

AptPath read_aptcl(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file + ": cannot open");
  AptPath path;
  double scale = 1e-3;  // millimetres
  arcsym::Vec3 axis = arcsym::Vec3::Zero();
  bool have_axis = false;
  std::string line, statement;
  int number = 0, first_line = 0;
  std::vector<double> v;
  while (std::getline(in, line)) {
    ++number;
    const auto comment = line.find("$$");
    if (comment != std::string::npos) line.erase(comment);
    line = trim(line);
    if (statement.empty()) first_line = number;
    if (!line.empty() && line.back() == '$') {  // continuation
      statement += line.substr(0, line.size() - 1);
      continue;
    }
    statement += line;
    const std::string st = upper(trim(statement));
    statement.clear();
    if (st.empty()) continue;
    auto fail = [&](const std::string& why) {
      throw std::runtime_error(file + ":" + std::to_string(first_line) + ": " + why);
    };
    const auto slash = st.find('/');
    const std::string major = trim(st.substr(0, slash));
    const std::string args = slash == std::string::npos ? "" : trim(st.substr(slash + 1));
    if (major == "UNITS") {
      if (args == "MM") {
        scale = 1e-3;
        path.units = "mm";
      } else if (args == "INCHES" || args == "INCH") {
        scale = 0.0254;
        path.units = "inches";
      } else {
        fail("UNITS/" + args + ": expected UNITS/MM or UNITS/INCHES");
      }
    } else if (major == "TLAXIS") {
      if (!numbers(args, v) || v.size() != 3) fail("TLAXIS needs i,j,k");
      axis = arcsym::Vec3(v[0], v[1], v[2]);
      if (axis.norm() < 1e-9) fail("TLAXIS has zero length");
      have_axis = true;
    } else if (major == "GOTO") {
      if (!numbers(args, v) || (v.size() != 3 && v.size() != 6))
        fail("GOTO needs x,y,z or x,y,z,i,j,k as numbers, got '" + args + "'");
      if (v.size() == 6) {
        axis = arcsym::Vec3(v[3], v[4], v[5]);
        if (axis.norm() < 1e-9) fail("tool axis i,j,k has zero length");
        have_axis = true;
      } else if (!have_axis) {
        fail("GOTO/x,y,z without a tool axis: give i,j,k here or a TLAXIS before");
      }
      path.points.push_back({scale * arcsym::Vec3(v[0], v[1], v[2]), axis.normalized()});
    }
    // Any other statement says nothing about the weld's geometry: ignored.
  }
  if (!statement.empty())
    throw std::runtime_error(file + ":" + std::to_string(first_line) +
                             ": the file ends inside a continued statement");
  if (path.points.empty()) throw std::runtime_error(file + ": no GOTO points");
  return path;
}

}  // namespace weldpath
