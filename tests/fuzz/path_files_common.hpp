// The CSV and APT-CL harnesses' common part: a path file loaded as `weldpath check` loads it
// (load_path_file at weldctl's default cycle), then its samples through the PathValidator,
// as check and the intake judge them. A bad file must be refused with std::runtime_error
// ("FILE:LINE: reason"); anything else escaping, a crash or a sanitizer report is a finding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "arcsym/firmware/path_validator.hpp"
#include "fuzz_files.hpp"
#include "path_files.hpp"

namespace arcsym::fuzz {

inline void load_and_validate(const char* name, const std::uint8_t* data, std::size_t size) {
  const std::string file = write_input(name, data, size);
  static const firmware::WeldctlConfig config;
  weldpath::LoadedPath path;
  try {
    path = weldpath::load_path_file(file, config.controller.dt, weldpath::Timing{});
  } catch (const std::runtime_error&) {
    return;  // refused with a reason: what a bad file gets
  }
  if (path.samples.empty()) std::abort();  // the loaders promise at least one sample
  static firmware::PathValidator validator(config);
  validator.begin(Vec7::Zero());
  firmware::RingSample out;
  // The validator rejects at the first bad sample; a few hundred cover start, jumps and rates.
  std::size_t k = 0;
  for (const weldpath::PathPoint& s : path.samples) {
    if (++k > 400 || validator.rejected()) break;
    validator.push({s.p, s.q}, out);
  }
  if (!validator.rejected()) validator.finish(out);
}

}  // namespace arcsym::fuzz
