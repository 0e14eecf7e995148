#pragma once
// Progress of a long write on stderr: a bar on a terminal, one line per step for programs that
// read it (`--progress lines`: "progress <done> <total>"), or nothing.

#include <chrono>
#include <cstdint>
#include <string>

namespace arcsym::fwupdate {

enum class ProgressStyle { automatic, bar, lines, none };

/// "14.9 MiB": how the tools write sizes.
std::string mib_text(std::uint64_t bytes);

class Progress {
 public:
  Progress(ProgressStyle style, std::string label, std::uint64_t total);
  void update(std::uint64_t done);
  /// Closes the bar's line.
  void finish();

 private:
  ProgressStyle style_;
  std::string label_;
  std::uint64_t total_;
  int last_permille_ = -1;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace arcsym::fwupdate
