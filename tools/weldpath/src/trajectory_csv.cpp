#include "trajectory_csv.hpp"

#include <charconv>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>

namespace weldpath {

namespace {
char* put(char* out, double v) {
  // 32 bytes hold any shortest-form double; std::to_chars never throws.
  return std::to_chars(out, out + 32, v).ptr;
}
}  // namespace

void write_trajectory_csv(const std::string& file, const std::vector<TrajectoryRow>& rows) {
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(file.c_str(), "w"), &std::fclose);
  if (!f) throw std::runtime_error("cannot write " + file + ": " + std::strerror(errno));
  std::fputs("t,theta1,theta2,theta3,theta4,theta5,theta6,theta7,px,py,pz,qx,qy,qz\n", f.get());
  char line[17 * 33 + 2];
  for (const TrajectoryRow& r : rows) {
    char* p = line;
    const double values[] = {r.t,        r.theta(0), r.theta(1), r.theta(2), r.theta(3),
                             r.theta(4), r.theta(5), r.theta(6), r.p(0),     r.p(1),
                             r.p(2),     r.q(0),     r.q(1),     r.q(2)};
    for (std::size_t i = 0; i < std::size(values); ++i) {
      if (i) *p++ = ',';
      p = put(p, values[i]);
    }
    *p++ = '\n';
    if (std::fwrite(line, 1, static_cast<std::size_t>(p - line), f.get()) !=
        static_cast<std::size_t>(p - line))
      throw std::runtime_error("write failed on " + file + ": " + std::strerror(errno));
  }
  if (std::fflush(f.get()) != 0)
    throw std::runtime_error("write failed on " + file + ": " + std::strerror(errno));
}

}  // namespace weldpath
