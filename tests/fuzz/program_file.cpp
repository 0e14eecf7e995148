// Fuzz harness: a weld program file (tools/weldpath/src/program_file.cpp) read as check,
// simulate and send read it: TOML, every value's type and range, the seams' geometry, the welds'
// durations and the overlap of their arc segments. A bad file must be refused with
// std::runtime_error ("FILE:LINE: reason"); a good one must hold what the planner relies on.
// Planning (inverse kinematics at every cycle) is left out: it takes the reader's output only.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>

#include "fuzz_files.hpp"
#include "program_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string file = arcsym::fuzz::write_input("program.toml", data, size);
  weldpath::WeldProgram p;
  try {
    p = weldpath::read_program_file(file);
  } catch (const std::runtime_error& e) {
    if (*e.what() == '\0') std::abort();  // a refusal says why
    return 0;
  }
  if (p.seams.empty()) std::abort();
  for (const weldpath::Seam& s : p.seams) {
    if (s.points.size() < 2 || !(s.speed > 0.0)) std::abort();
    if (!(s.arc_end - s.arc_start >= 1e-3) || !std::isfinite(s.arc_end)) std::abort();
  }
  return 0;
}
