// Fuzz harness: the cell file (firmware/cell/src/cell_file.cpp), with the shipped cells' directory
// as its base (a urdf = "ur5e.urdf" reads the real one) and the host's URDF reader. A bad cell
// comes back as ok = false with a reason; a good one written out resolved
// (resolved_cell_text, what `weldpath cell resolve` writes) must read back as a good cell.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "arcsym/cell/cell_file.hpp"
#include "arcsym/urdf/urdf_chain.hpp"

using namespace arcsym::cell;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const CellResult r =
      parse_cell(text, "cell.toml", ARCSYM_CELLS_DIR, arcsym::urdf::read_urdf_chain);
  if (!r.ok) {
    if (r.error.empty()) std::abort();
    return 0;
  }
  const CellResult again =
      parse_cell(resolved_cell_text(r.cell), "resolved.toml", ARCSYM_CELLS_DIR);
  if (!again.ok) std::abort();
  return 0;
}
