#include "trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace drive_master {

using arcsym::hal::JointVector;
using arcsym::hal::kAxes;

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(item);
  return out;
}

}  // namespace

Trajectory read_csv(const std::string& path, double max_seconds) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ": empty file");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  const std::vector<std::string> head = split(line);
  auto column = [&](const std::string& name) {
    const auto it = std::find(head.begin(), head.end(), name);
    if (it == head.end()) throw std::runtime_error(path + ": header has no column '" + name + "'");
    return static_cast<std::size_t>(it - head.begin());
  };
  const std::size_t ct = column("t");
  std::size_t cq[kAxes];
  for (std::size_t i = 0; i < kAxes; ++i) cq[i] = column("theta" + std::to_string(i + 1));
  Trajectory tr;
  for (std::size_t lineno = 2; std::getline(in, line); ++lineno) {
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> f = split(line);
    if (f.size() != head.size())
      throw std::runtime_error(path + ":" + std::to_string(lineno) + ": wrong number of fields");
    try {
      const double t = std::stod(f[ct]);
      if (!tr.t.empty() && !(t > tr.t.back())) throw std::runtime_error("time does not increase");
      JointVector q{};
      for (std::size_t i = 0; i < kAxes; ++i) q[i] = std::stod(f[cq[i]]);
      for (double v : q)
        if (!std::isfinite(v)) throw std::runtime_error("non-finite joint value");
      tr.t.push_back(t);
      tr.q.push_back(q);
      if (max_seconds > 0.0 && t - tr.t.front() > max_seconds) break;
    } catch (const std::exception& e) {
      throw std::runtime_error(path + ":" + std::to_string(lineno) + ": " + e.what());
    }
  }
  if (tr.t.empty()) throw std::runtime_error(path + ": no samples");
  return tr;
}

Trajectory demo(const JointVector& start, double seconds, double amplitude) {
  Trajectory tr;
  const int n = std::max(2, static_cast<int>(seconds * 1000.0));
  for (int k = 0; k <= n; ++k) {
    const double s = static_cast<double>(k) / n;
    // Out to a new position with zero end velocity, alternate joints in opposite directions,
    // so that the final comparison is made away from the start.
    JointVector q{};
    for (std::size_t i = 0; i < kAxes; ++i) {
      const double w = 0.5 * (1.0 - std::cos(std::numbers::pi * s));
      q[i] = start[i] + amplitude * (i % 2 ? -w : w) * (1.0 - 0.1 * static_cast<double>(i));
    }
    tr.t.push_back(s * seconds);
    tr.q.push_back(q);
  }
  return tr;
}

std::vector<JointVector> resample(const Trajectory& tr, double dt, double max_seconds) {
  std::vector<JointVector> out;
  const double t0 = tr.t.front();
  double end = tr.t.back() - t0;
  if (max_seconds > 0.0) end = std::min(end, max_seconds);
  std::size_t j = 0;
  for (std::size_t k = 0;; ++k) {
    const double t = static_cast<double>(k) * dt;
    if (t > end + 1e-12) break;
    const double ta = t + t0;
    while (j + 1 < tr.t.size() && tr.t[j + 1] <= ta) ++j;
    if (j + 1 >= tr.t.size()) {
      out.push_back(tr.q.back());
      continue;
    }
    const double u = (ta - tr.t[j]) / (tr.t[j + 1] - tr.t[j]);
    JointVector q{};
    for (std::size_t i = 0; i < kAxes; ++i) q[i] = tr.q[j][i] + u * (tr.q[j + 1][i] - tr.q[j][i]);
    out.push_back(q);
  }
  return out;
}

std::vector<JointVector> approach(const JointVector& a, const JointVector& b, double speed,
                                  double dt, double min_seconds) {
  double dmax = 0.0;
  for (std::size_t i = 0; i < kAxes; ++i) dmax = std::max(dmax, std::fabs(b[i] - a[i]));
  // Cosine blend: peak speed = (pi / 2) * distance / duration.
  const double T = std::max(min_seconds, std::numbers::pi / 2.0 * dmax / speed);
  const int n = std::max(1, static_cast<int>(std::ceil(T / dt)));
  std::vector<JointVector> out;
  for (int k = 1; k <= n; ++k) {
    const double s = 0.5 * (1.0 - std::cos(std::numbers::pi * k / n));
    JointVector q{};
    for (std::size_t i = 0; i < kAxes; ++i) q[i] = a[i] + s * (b[i] - a[i]);
    out.push_back(q);
  }
  return out;
}

}  // namespace drive_master
