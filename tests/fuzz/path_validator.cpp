// Fuzz harness: the PathValidator (firmware/src/path_validator.cpp) on raw samples, the form a
// PATH_SAMPLES frame hands it: the input is the start joints (7 doubles) then samples of six
// doubles (tip p, tool axis q), any bit pattern (NaN, infinities, huge and tiny values). It must
// reject what it cannot run with a reason, never crash; what it accepts must be finite and
// its dry run inside the supervision's margins and speeds.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "arcsym/firmware/path_validator.hpp"

using namespace arcsym;
using namespace arcsym::firmware;

namespace {

double f64(const std::uint8_t* p) {
  double v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

// A sample handed out is finite; while nothing was rejected, the dry run's figures are inside
// the supervision's limits.
void check(const RingSample& s, const PathValidator& v, const WeldctlConfig& c) {
  if (!s.sample.pose.p.allFinite() || !s.sample.pose.R.allFinite() || !s.sample.twist.allFinite())
    std::abort();
  if (v.rejected()) return;
  const ValidationFigures& f = v.figures();
  for (int j = 0; j < 6; ++j)
    if (!(f.min_margin(j) >= c.supervision.limit_margin_rad) ||
        !(f.max_rate(j) <= c.supervision.max_velocity(j)))
      std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const WeldctlConfig config;
  static PathValidator validator(config);
  if (size < 7 * 8) return 0;
  Vec7 start;
  for (int j = 0; j < 7; ++j) start(j) = f64(data + 8 * j);
  data += 56;
  size -= 56;
  validator.begin(start);
  RingSample out;
  for (std::size_t off = 0; off + 48 <= size && !validator.rejected(); off += 48) {
    const PartSample s{Vec3(f64(data + off), f64(data + off + 8), f64(data + off + 16)),
                       Vec3(f64(data + off + 24), f64(data + off + 32), f64(data + off + 40))};
    if (validator.push(s, out)) check(out, validator, config);
  }
  if (!validator.rejected() && validator.finish(out)) check(out, validator, config);
  if (validator.rejected() && validator.reason()[0] == '\0') std::abort();
  return 0;
}
