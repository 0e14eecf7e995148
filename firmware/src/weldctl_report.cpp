#include "weldctl_report.hpp"

#include <cinttypes>
#include <cstdio>

#include "arcsym/hal/clock.hpp"

namespace arcsym::firmware::app {

namespace {

void write_histogram(FILE* f, const char* name, const TimingHistogram& h) {
  std::fprintf(f,
               "  \"%s\": {\"count\": %" PRIu64 ", \"p50_ns\": %" PRIu64 ", \"p99_ns\": %" PRIu64
               ", \"p999_ns\": %" PRIu64 ", \"max_ns\": %" PRIu64 ", \"overflow\": %" PRIu64
               ", \"bin_ns\": %u, \"bins\": [",
               name, h.count(), h.percentile_ns(0.5), h.percentile_ns(0.99), h.percentile_ns(0.999),
               h.max_ns(), h.overflow(), TimingHistogram::kBinNs);
  bool first = true;
  for (std::uint32_t i = 0; i < TimingHistogram::kBins; ++i) {
    if (h.bin(i) == 0) continue;
    std::fprintf(f, "%s[%u, %" PRIu64 "]", first ? "" : ", ", i, h.bin(i));
    first = false;
  }
  std::fprintf(f, "]}");
}

}  // namespace

bool write_json(const std::string& path, const WeldctlConfig& cfg, const LoopTiming& t,
                const RealtimeReport& rt, std::uint64_t heap, const ControllerStatus& st) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return false;
  std::fprintf(f, "{\n  \"program\": \"weldctl --bench-cycle\",\n  \"period_ns\": %" PRId64 ",\n",
               hal::ns_from_seconds(cfg.controller.dt));
  std::fprintf(f,
               "  \"cycles\": %" PRIu64 ",\n  \"overruns\": %" PRIu64
               ",\n  \"missed_releases\": %" PRIu64 ",\n",
               t.cycles, t.overruns, t.missed_releases);
  std::fprintf(f, "  \"cpu\": %d,\n  \"pinned\": %s,\n  \"sched_fifo\": %s,\n  \"priority\": %d,\n",
               cfg.cpu, rt.pinned ? "true" : "false", rt.fifo ? "true" : "false", rt.priority);
  std::fprintf(f, "  \"memory_locked\": %s,\n  \"heap_allocations\": %" PRIu64 ",\n",
               rt.memory_locked ? "true" : "false", heap);
  std::fprintf(f, "  \"state\": \"%s\",\n  \"last_stop\": \"%s\",\n  \"path_samples\": %u,\n",
               to_string(st.state), to_string(st.last_stop), st.path_index);
  write_histogram(f, "latency", t.latency);
  std::fprintf(f, ",\n");
  write_histogram(f, "compute", t.compute);
  std::fprintf(f, "\n}\n");
  return std::fclose(f) == 0;
}

}  // namespace arcsym::firmware::app
