#pragma once
// What the update tools report: an outcome (the programs' exit status) and one line.

#include <string>

namespace arcsym::fwupdate {

/// Exit statuses of the tools: refusals are not I/O failures.
enum class Outcome { ok = 0, usage = 2, refused = 3, io_error = 4 };

struct Result {
  Outcome outcome = Outcome::ok;
  std::string message;  ///< one line: what was done, or why not
};

}  // namespace arcsym::fwupdate
