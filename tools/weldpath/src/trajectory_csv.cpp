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

namespace {

/// Writes the header and then row(i) for i in [0, count); row(i) gives the i-th row to write.
template <class Row>
void write_csv(const std::string& file, std::size_t count, Row row) {
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(file.c_str(), "w"), &std::fclose);
  if (!f) throw std::runtime_error("cannot write " + file + ": " + std::strerror(errno));
  std::fputs("t,theta1,theta2,theta3,theta4,theta5,theta6,theta7,px,py,pz,qx,qy,qz\n", f.get());
  char line[17 * 33 + 2];
  for (std::size_t k = 0; k < count; ++k) {
    const TrajectoryRow& r = row(k);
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

}  // namespace

void write_trajectory_csv(const std::string& file, const std::vector<TrajectoryRow>& rows) {
  write_csv(file, rows.size(), [&](std::size_t k) -> const TrajectoryRow& { return rows[k]; });
}

void write_trajectory_csv(const std::string& file, const std::vector<TrajectoryRow>& rows,
                          const std::vector<std::size_t>& pick) {
  write_csv(file, pick.size(),
            [&](std::size_t k) -> const TrajectoryRow& { return rows.at(pick[k]); });
}

}  // namespace weldpath
