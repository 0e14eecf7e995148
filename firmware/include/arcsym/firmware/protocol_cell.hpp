/// \file
/// The controller's cell on the intake: its identity (name and the SHA-256 of
/// cell::cell_identity_text, carried in HELLO_ACK) and its resolved text (sent in parts as
/// CELL_TEXT), so that a host plans with the cell weldctl runs and refuses to plan with another.
/// Start-up only: cell_identity() allocates (it writes the text out); the digest helpers do not.
#pragma once

#include <array>
#include <cstddef>
#include <string>

#include "arcsym/cell/cell.hpp"
#include "arcsym/firmware/protocol_hmac.hpp"

namespace arcsym::firmware::protocol {

/// A cell as the intake names it.
struct CellIdentity {
  std::array<char, 32> name{};  ///< the cell's name, cut to 31 bytes, NUL-padded
  Digest digest{};              ///< SHA-256 of cell::cell_identity_text(cell)
  std::string text;             ///< cell::resolved_cell_text(cell): what CELL_TEXT sends
};

/// Reads the cell; fills its name, digest and resolved text.
CellIdentity cell_identity(const cell::Cell& cell);

/// The digest as 64 lowercase hex digits and a NUL into out (at least 65 bytes).
void digest_hex(const Digest& d, char* out, std::size_t n);

}  // namespace arcsym::firmware::protocol
