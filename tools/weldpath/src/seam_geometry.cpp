#include "seam_geometry.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include "aptcl_path.hpp"

namespace weldpath {

using arcsym::Vec3;

namespace {

constexpr int kPointsPerTurn = 360;  // one point a degree: the spline does the rest

int steps_for(double sweep) {
  return std::max(
      2, static_cast<int>(std::ceil(std::abs(sweep) / (2.0 * 3.141592653589793) * kPointsPerTurn)));
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

}  // namespace

std::vector<SeamPoint> pipe_bride_seam(double radius, const Vec3& center, double start_angle,
                                       double sweep) {
  std::vector<SeamPoint> out;
  const int n = steps_for(sweep);
  for (int k = 0; k <= n; ++k) {
    const double a = start_angle + sweep * k / n;
    const Vec3 radial(std::cos(a), std::sin(a), 0.0);
    out.push_back({center + radius * radial, Vec3::UnitZ(), radial});
  }
  return out;
}

std::vector<SeamPoint> saddle_seam(const SaddleGeometry& g) {
  const double r = g.branch_radius, R = g.main_radius, al = g.axis_angle;
  if (!(r > 0.0) || !(R > 0.0)) throw std::runtime_error("pipe radii must be > 0");
  if (std::abs(g.offset) + r >= R)
    throw std::runtime_error(
        "the branch pipe (radius + offset) must be narrower than the main pipe");
  // The saddle's own frame: main axis x, branch axis a in the xz plane, shifted by offset in y.
  const Vec3 a(std::cos(al), 0.0, std::sin(al));
  const Vec3 e1(std::sin(al), 0.0, -std::cos(al));
  const Vec3 e2 = a.cross(e1);
  const arcsym::Mat3 yaw = Eigen::AngleAxisd(g.yaw, Vec3::UnitZ()).toRotationMatrix();
  std::vector<SeamPoint> out;
  const int n = steps_for(g.sweep);
  for (int k = 0; k <= n; ++k) {
    const double phi = g.start_angle + g.sweep * k / n;
    const double y = g.offset + r * std::sin(phi);
    // The branch wall point at height h along a lies on the main pipe's top: z = sqrt(R^2 - y^2).
    const double h = (std::sqrt(R * R - y * y) + r * std::cos(phi) * std::cos(al)) / std::sin(al);
    const Vec3 p = Vec3(0.0, g.offset, 0.0) + h * a + r * (std::cos(phi) * e1 + std::sin(phi) * e2);
    const Vec3 n_main = Vec3(0.0, p.y(), p.z()) / R;
    const Vec3 n_branch = std::cos(phi) * e1 + std::sin(phi) * e2;
    out.push_back({g.main_axis_point + yaw * p, yaw * n_main, yaw * n_branch});
  }
  return out;
}

std::vector<SeamPoint> fillet_seam(const Vec3& start, const Vec3& end, const Vec3& n1,
                                   const Vec3& n2) {
  return {{start, n1.normalized(), n2.normalized()}, {end, n1.normalized(), n2.normalized()}};
}

std::vector<SeamPoint> seam_from_file(const std::string& file) {
  const bool csv = file.size() >= 4 && file.compare(file.size() - 4, 4, ".csv") == 0;
  std::vector<SeamPoint> out;
  if (!csv) {
    for (const PathPoint& p : read_aptcl(file).points) out.push_back({p.p, p.q, Vec3::Zero()});
    return out;
  }
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file + ": cannot open");
  std::string line;
  int number = 0;
  std::size_t columns = 0;
  auto fail = [&](const std::string& why) {
    throw std::runtime_error(file + ":" + std::to_string(number) + ": " + why);
  };
  while (std::getline(in, line)) {
    ++number;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    std::vector<std::string> f;
    std::size_t start = 0;
    for (;;) {
      const auto comma = t.find(',', start);
      f.push_back(trim(t.substr(start, comma - start)));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    if (columns == 0) {
      const std::vector<std::string> one = {"px", "py", "pz", "nx", "ny", "nz"};
      std::vector<std::string> two = one;
      for (const char* k : {"n2x", "n2y", "n2z"}) two.push_back(k);
      if (f == one || f == two) {
        columns = f.size();
        continue;
      }
      fail("header must be px,py,pz,nx,ny,nz[,n2x,n2y,n2z], got '" + t + "'");
    }
    if (f.size() != columns)
      fail("expected " + std::to_string(columns) + " values, got " + std::to_string(f.size()));
    double v[9] = {};
    for (std::size_t i = 0; i < columns; ++i) {
      const char* b = f[i].data();
      const char* e = b + f[i].size();
      const auto [ptr, ec] = std::from_chars(b, e, v[i]);
      if (ec != std::errc() || ptr != e || !std::isfinite(v[i]))
        fail("'" + f[i] + "' is not a finite number");
    }
    SeamPoint p;
    p.p = Vec3(v[0], v[1], v[2]);
    const Vec3 n1(v[3], v[4], v[5]), n2(v[6], v[7], v[8]);
    if (n1.norm() < 1e-9) fail("surface normal (nx,ny,nz) has zero length");
    p.n1 = n1.normalized();
    if (columns == 9) {
      if (n2.norm() < 1e-9) fail("second surface normal (n2x,n2y,n2z) has zero length");
      p.n2 = n2.normalized();
    }
    out.push_back(p);
  }
  if (columns == 0) throw std::runtime_error(file + ": empty (no header px,py,pz,nx,ny,nz)");
  if (out.size() < 2) throw std::runtime_error(file + ": a seam needs two points or more");
  return out;
}

SeamCurve::SeamCurve(const std::vector<SeamPoint>& points) {
  std::vector<double> x;
  std::vector<std::vector<double>> y;
  double s = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const SeamPoint& q = points[i];
    if (i > 0) {
      const double step = (q.p - points[i - 1].p).norm();
      if (step < 1e-9) continue;  // a repeated point
      s += step;
    }
    if (q.n2.norm() > 0.5) two_surfaces_ = true;
    x.push_back(s);
    y.push_back(
        {q.p.x(), q.p.y(), q.p.z(), q.n1.x(), q.n1.y(), q.n1.z(), q.n2.x(), q.n2.y(), q.n2.z()});
  }
  if (x.size() < 2) throw std::runtime_error("a seam needs two distinct points or more");
  length_ = s;
  spline_ = CubicSpline(std::move(x), y);
}

SeamFrame SeamCurve::at(double s) const {
  double v[9], d[9];
  spline_.eval(s, v, d);
  SeamFrame f;
  f.p = Vec3(v[0], v[1], v[2]);
  f.t = Vec3(d[0], d[1], d[2]).normalized();
  auto across = [&](const Vec3& n) { return (n - n.dot(f.t) * f.t).normalized(); };
  f.n1 = across(Vec3(v[3], v[4], v[5]));
  f.two_surfaces = two_surfaces_;
  f.n2 = two_surfaces_ ? across(Vec3(v[6], v[7], v[8])) : Vec3::Zero();
  return f;
}

}  // namespace weldpath
