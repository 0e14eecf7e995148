// Fuzz harness: weldctl.toml (firmware/src/config_file.cpp, toml++ in its no-exceptions mode).
// The text is read as if it lay beside the shipped cells (a [cell] file = "x.toml" names one of
// them), with the host's URDF reader. A bad file must come back as ok = false with a
// "file:line: reason"; a crash or sanitizer report is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "arcsym/firmware/config_file.hpp"
#include "arcsym/urdf/urdf_chain.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const arcsym::firmware::ConfigResult r = arcsym::firmware::parse_config(
      text, ARCSYM_CELLS_DIR "/weldctl.toml", arcsym::urdf::read_urdf_chain);
  if (!r.ok && r.error.empty()) std::abort();
  return 0;
}
