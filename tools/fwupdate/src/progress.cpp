#include "arcsym/fwupdate/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace arcsym::fwupdate {

std::string mib_text(std::uint64_t bytes) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f MiB", static_cast<double>(bytes) / (1024.0 * 1024.0));
  return b;
}

Progress::Progress(ProgressStyle style, std::string label, std::uint64_t total)
    : style_(style),
      label_(std::move(label)),
      total_(total),
      start_(std::chrono::steady_clock::now()) {
  if (style_ == ProgressStyle::automatic)
    style_ = ::isatty(STDERR_FILENO) ? ProgressStyle::bar : ProgressStyle::none;
}

void Progress::update(std::uint64_t done) {
  if (style_ == ProgressStyle::lines) {
    std::fprintf(stderr, "progress %llu %llu\n", static_cast<unsigned long long>(done),
                 static_cast<unsigned long long>(total_));
    std::fflush(stderr);
    return;
  }
  if (style_ != ProgressStyle::bar) return;
  const int permille = total_ ? static_cast<int>(done * 1000 / total_) : 1000;
  if (permille == last_permille_) return;
  last_permille_ = permille;
  constexpr int kWidth = 40;
  char bar[kWidth + 1];
  for (int i = 0; i < kWidth; ++i) bar[i] = i < permille * kWidth / 1000 ? '#' : '.';
  bar[kWidth] = '\0';
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double mib = static_cast<double>(done) / (1024.0 * 1024.0);
  std::fprintf(stderr, "\r%s [%s] %5.1f%% %6.1f/%.1f MiB %5.1f MiB/s", label_.c_str(), bar,
               permille / 10.0, mib, static_cast<double>(total_) / (1024.0 * 1024.0),
               s > 0 ? mib / s : 0.0);
  std::fflush(stderr);
}

void Progress::finish() {
  if (style_ == ProgressStyle::bar) std::fputc('\n', stderr);
}

}  // namespace arcsym::fwupdate
