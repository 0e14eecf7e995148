#include "arcsym/firmware/protocol_cell.hpp"

#include <cstdio>

#include "arcsym/cell/cell_file.hpp"

namespace arcsym::firmware::protocol {

CellIdentity cell_identity(const cell::Cell& cell) {
  CellIdentity id;
  std::snprintf(id.name.data(), id.name.size(), "%s", cell.name.c_str());
  const std::string t = cell::cell_identity_text(cell);
  Sha256 h;
  h.update(reinterpret_cast<const std::uint8_t*>(t.data()), t.size());
  id.digest = h.finish();
  id.text = cell::resolved_cell_text(cell);
  return id;
}

void digest_hex(const Digest& d, char* out, std::size_t n) {
  if (n == 0) return;
  std::size_t k = 0;
  for (std::size_t i = 0; i < d.size() && k + 2 < n; ++i, k += 2)
    std::snprintf(out + k, 3, "%02x", d[i]);
  out[k < n ? k : n - 1] = '\0';
}

}  // namespace arcsym::firmware::protocol
