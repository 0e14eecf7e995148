// arcsym_fault_campaign: the randomised fault campaign (fault_campaign.hpp) over a range of
// seeds, with a summary: seeds, faults drawn per kind, stops per reason, worst margins. A seed
// that breaks an invariant prints what broke and a one-line command that runs it again alone.
//
// usage: arcsym_fault_campaign [--seeds N] [--first S] [--verbose]
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "arcsym/firmware/controller_status.hpp"
#include "fault_campaign.hpp"

namespace arcsym::firmware {
// cycle_loop.cpp reads weldctl's heap counter; nothing counts into this one.
std::atomic<std::uint64_t> g_heap_calls{0};
}  // namespace arcsym::firmware

int main(int argc, char** argv) {
  std::uint64_t seeds = 100, first = 1;
  bool verbose = false;
  for (int i = 1; i < argc; ++i) {
    const bool has_value = i + 1 < argc;
    if (!std::strcmp(argv[i], "--seeds") && has_value) {
      seeds = std::strtoull(argv[++i], nullptr, 10);
    } else if (!std::strcmp(argv[i], "--first") && has_value) {
      first = std::strtoull(argv[++i], nullptr, 10);
    } else if (!std::strcmp(argv[i], "--verbose")) {
      verbose = true;
    } else {
      std::fprintf(stderr, "usage: arcsym_fault_campaign [--seeds N] [--first S] [--verbose]\n");
      return 2;
    }
  }
  using namespace arcsym::faults;
  std::uint64_t failed = 0, cycles = 0;
  std::uint64_t faults[kFaultTypes] = {}, stops[kReasons] = {};
  double margin = 1e9, vel = 0, acc = 0, stop = 0;
  std::uint32_t detect = 0;
  for (std::uint64_t s = first; s < first + seeds; ++s) {
    const SeedResult r = run_seed(s, verbose);
    cycles += r.cycles;
    for (std::size_t i = 0; i < kFaultTypes; ++i) faults[i] += r.faults[i];
    for (std::size_t i = 0; i < kReasons; ++i) stops[i] += r.stops[i];
    margin = r.min_band_margin_rad < margin ? r.min_band_margin_rad : margin;
    vel = r.max_velocity_ratio > vel ? r.max_velocity_ratio : vel;
    acc = r.max_accel_ratio > acc ? r.max_accel_ratio : acc;
    stop = r.max_stop_ratio > stop ? r.max_stop_ratio : stop;
    detect = r.max_detect_cycles > detect ? r.max_detect_cycles : detect;
    if (!r.ok) {
      ++failed;
      std::printf("FAIL seed %" PRIu64
                  " (%s): %s\n  reproduce: tools/arcsym faults --seeds 1 --first %" PRIu64
                  " --verbose\n",
                  s, r.weld.c_str(), r.failure.c_str(), s);
    }
  }
  std::printf("faults: %" PRIu64 " seeds (%" PRIu64 " to %" PRIu64 "), %" PRIu64 " cycles, %" PRIu64
              " failed\n",
              seeds, first, first + seeds - 1, cycles, failed);
  std::printf("faults drawn:");
  for (std::size_t i = 0; i < kFaultTypes; ++i)
    std::printf("%s %s %" PRIu64, i ? "," : "", to_string(static_cast<FaultType>(i)), faults[i]);
  std::printf("\nstops:");
  bool any = false;
  for (std::size_t i = 0; i < kReasons; ++i) {
    if (stops[i] == 0) continue;
    std::printf("%s %s %" PRIu64, any ? "," : "",
                arcsym::firmware::to_string(static_cast<arcsym::firmware::StopReason>(i)),
                stops[i]);
    any = true;
  }
  std::printf(
      "\nworst: band margin %.4f rad (inside the %s), velocity %.3f of its limit, "
      "acceleration %.3f of its limit, controlled stop %.3f of its bound, fault noticed "
      "after %u cycles\n",
      std::abs(margin), "limits minus margin", vel, acc, stop, detect);
  return failed == 0 ? 0 : 1;
}
