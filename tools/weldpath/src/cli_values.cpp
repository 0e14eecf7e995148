#include "cli_values.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace weldpath {

arcsym::Vec6 parse_vec6(const std::string& text, const std::string& what) {
  const std::vector<double> v = parse_numbers(text, 6, what);
  arcsym::Vec6 out;
  for (int i = 0; i < 6; ++i) out(i) = v[i];
  return out;
}

arcsym::Pose placement_from_values(double x, double y, double z, double yaw, double roll,
                                   double pitch) {
  arcsym::Pose p;
  p.p = arcsym::Vec3(x, y, z);
  p.R = (Eigen::AngleAxisd(yaw, arcsym::Vec3::UnitZ()) *
         Eigen::AngleAxisd(pitch, arcsym::Vec3::UnitY()) *
         Eigen::AngleAxisd(roll, arcsym::Vec3::UnitX()))
            .toRotationMatrix();
  return p;
}

arcsym::Pose parse_placement(const std::string& text) {
  const std::size_t n = static_cast<std::size_t>(std::count(text.begin(), text.end(), ',')) + 1;
  const std::vector<double> v =
      parse_numbers(text, n == 6 ? 6 : 4, "--placement x,y,z,yaw[,roll,pitch]");
  return v.size() == 6 ? placement_from_values(v[0], v[1], v[2], v[3], v[4], v[5])
                       : placement_from_values(v[0], v[1], v[2], v[3]);
}

PlacementArg parse_placement_arg(const std::string& text) {
  PlacementArg a;
  const bool looks_like_file = text.size() > 5 && text.substr(text.size() - 5) == ".json";
  if (!looks_like_file && !std::filesystem::is_regular_file(text)) {
    const std::size_t n = static_cast<std::size_t>(std::count(text.begin(), text.end(), ',')) + 1;
    const std::vector<double> v =
        parse_numbers(text, n == 6 ? 6 : 4, "--placement x,y,z,yaw[,roll,pitch]");
    std::copy(v.begin(), v.end(), a.values.begin());
    a.pose = placement_from_values(a.values[0], a.values[1], a.values[2], a.values[3], a.values[4],
                                   a.values[5]);
    return a;
  }
  std::ifstream f(text);
  if (!f) throw std::runtime_error("--placement: cannot read " + text);
  try {
    const nlohmann::json j = nlohmann::json::parse(f);
    const nlohmann::json& p = j.at("placement");
    a.values = {p.at("x").get<double>(),   p.at("y").get<double>(), p.at("z").get<double>(),
                p.at("yaw").get<double>(), p.value("roll", 0.0),    p.value("pitch", 0.0)};
    a.pose = placement_from_values(a.values[0], a.values[1], a.values[2], a.values[3], a.values[4],
                                   a.values[5]);
    if (j.contains("theta_lambda_rad")) {
      const std::vector<double> t = j.at("theta_lambda_rad").get<std::vector<double>>();
      if (t.size() != 6) throw std::runtime_error("theta_lambda_rad needs 6 values");
      arcsym::Vec6 v;
      for (int i = 0; i < 6; ++i) v(i) = t[static_cast<std::size_t>(i)];
      a.theta_lambda = v;
    }
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error("--placement " + text + ": not a placement.json (" + e.what() + ")");
  }
  return a;
}

}  // namespace weldpath
