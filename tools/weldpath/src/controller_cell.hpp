// The cell a command that talks to weldctl plans with: the controller's own. Its identity (name
// and SHA-256 of the cell's identity text) comes in HELLO_ACK; its resolved text in CELL_TEXT
// parts. A --cell that is not the controller's cell is refused with both names and digests, so
// a plan is never made for another robot than the one that runs it.
#pragma once

#include <string>

#include "arcsym/cell/cell.hpp"
#include "arcsym/firmware/protocol_messages.hpp"
#include "client.hpp"

namespace weldpath {

/// "NAME (sha256 0123456789ab)": a cell as messages name it (the digest's first 12 digits).
std::string cell_label(const std::string& name, const arcsym::firmware::protocol::Digest& d);

/// The controller's cell text, fetched with CELL_REQ from offset 0 to its end. Throws on an
/// ERROR, a malformed or inconsistent part, or more parts than the text can need.
std::string fetch_cell_text(IntakeClient& c);

/// The cell to plan with for the controller behind `c` (HELLO already answered with `hello`).
/// With `cell_file` (--cell): that cell, when its identity is the controller's; otherwise throws
/// naming both cells. Without: the built-in Puma cell when it is the controller's (in its DH
/// form, as weldctl runs it), else the controller's cell fetched and checked against its digest.
arcsym::cell::Cell controller_cell(IntakeClient& c,
                                   const arcsym::firmware::protocol::HelloAck& hello,
                                   const std::string& cell_file);

}  // namespace weldpath
