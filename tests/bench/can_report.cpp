// arcsym_bench_can_report: the SocketCAN half of the target benchmark. Reads what one boot of the
// Linux target wrote (tools/can-rtt/guest/target-can.sh) and computes, per cycle or burst:
//
//   master, user space   can-rtt's own samples: t0 before CanopenMaster::cycle() to the read of
//                        the last drive's TPDO1 (both CLOCK_MONOTONIC in the master process);
//   master, kernel ts    the same cycles in candump's log (SO_TIMESTAMP, taken when each frame
//                        entered the vcan receive path): first RPDO1 to the last TPDO1 answering
//                        that cycle's SYNC;
//   echo, kernel ts      cangen bursts of E frames answered frame by frame by canfdtest's DUT
//                        echo, in candump's log: first request to the last echo;
//   one-way, kernel ts   cangen bursts of N frames with nobody answering: first to last frame.
//
// Percentiles are nearest-rank over the samples, in microseconds (candump logs have 1 us
// resolution). Writes one JSON file and prints the table.
//
// usage: arcsym_bench_can_report --dir DIR --out FILE.json [--echo-burst 7] [--oneway-burst 13]
//          [--dut-sleep-slack-us 1000]
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace {

using nlohmann::json;

struct Frame {
  std::int64_t ts_us = 0;
  std::uint32_t id = 0;
};

// candump -L: "(1797135359.053732) vcan0 077#0001020304050607"; other lines are skipped.
std::vector<Frame> read_candump(const std::string& path, bool& ok) {
  std::vector<Frame> v;
  std::ifstream f(path);
  ok = static_cast<bool>(f);
  std::string line;
  while (std::getline(f, line)) {
    if (line.size() < 20 || line[0] != '(') continue;
    const auto dot = line.find('.');
    const auto close = line.find(')');
    const auto hash = line.find('#');
    if (dot == std::string::npos || close == std::string::npos || hash == std::string::npos ||
        close < dot)
      continue;
    const auto sp = line.rfind(' ', hash);
    if (sp == std::string::npos) continue;
    Frame fr;
    const std::int64_t sec = std::strtoll(line.c_str() + 1, nullptr, 10);
    std::string frac = line.substr(dot + 1, close - dot - 1);
    frac.resize(6, '0');
    fr.ts_us = sec * 1'000'000 + std::strtoll(frac.c_str(), nullptr, 10);
    fr.id = static_cast<std::uint32_t>(std::strtoul(line.c_str() + sp + 1, nullptr, 16));
    v.push_back(fr);
  }
  return v;
}

json stats(std::vector<double> v) {
  if (v.empty()) return json{{"count", 0}};
  std::sort(v.begin(), v.end());
  auto rank = [&](double q) {
    const auto k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
    return v[std::clamp<std::size_t>(k, 1, v.size()) - 1];
  };
  double sum = 0;
  for (double x : v) sum += x;
  auto r1 = [](double x) { return std::round(x * 10.0) / 10.0; };
  return json{{"count", v.size()},     {"min", r1(v.front())},
              {"p50", r1(rank(0.5))},  {"p90", r1(rank(0.9))},
              {"p99", r1(rank(0.99))}, {"p99_9", r1(rank(0.999))},
              {"max", r1(v.back())},   {"mean", r1(sum / static_cast<double>(v.size()))}};
}

// can-rtt --samples: "rtt_ns send_ns pre_ns" per measured cycle; rtt -1 timeout, 0 excluded.
void read_samples(const std::string& path, std::vector<double>& rtt, std::vector<double>& send,
                  std::vector<double>& pre) {
  std::ifstream f(path);
  std::string line;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream in(line);
    long long r = 0, s = 0, p = 0;
    if (!(in >> r >> s >> p) || r <= 0) continue;
    rtt.push_back(static_cast<double>(r) / 1e3);
    send.push_back(static_cast<double>(s) / 1e3);
    pre.push_back(static_cast<double>(p) / 1e3);
  }
}

// The master's cycles in candump's log, inside [first_us, last_us] (can-rtt's measured window).
// A cycle starts with the first RPDO1 after the previous SYNC and is answered by the TPDO1s that
// follow its SYNC; TPDO1s between the next cycle's first RPDO1 and its SYNC still count for it.
json master_from_log(const std::vector<Frame>& log, std::int64_t first_us, std::int64_t last_us,
                     unsigned drives) {
  struct Cycle {
    std::int64_t start = -1, sync = -1, done = -1;
    std::uint32_t got = 0;
  };
  const std::uint32_t all = (1u << drives) - 1;
  std::vector<double> rtt, send_span, response;
  std::size_t incomplete = 0, excluded = 0, in_window = 0;
  Cycle pending, active;
  bool prev_incomplete = false;
  auto finish = [&](const Cycle& c) {
    if (c.sync < 0) return;
    const bool inside = c.start >= first_us && c.start <= last_us;
    const bool complete = c.got == all;
    if (inside) {
      ++in_window;
      if (!complete) {
        ++incomplete;
      } else if (prev_incomplete) {
        ++excluded;
      } else {
        rtt.push_back(static_cast<double>(c.done - c.start));
        send_span.push_back(static_cast<double>(c.sync - c.start));
        response.push_back(static_cast<double>(c.done - c.sync));
      }
    }
    prev_incomplete = !complete;
  };
  for (const Frame& f : log) {
    if (f.id > 0x200 && f.id <= 0x200 + drives) {
      if (pending.start < 0) pending.start = f.ts_us;
    } else if (f.id == 0x080) {
      if (pending.start < 0) pending.start = f.ts_us;
      finish(active);
      active = pending;
      active.sync = f.ts_us;
      pending = Cycle{};
    } else if (f.id > 0x180 && f.id <= 0x180 + drives && active.sync >= 0 && active.got != all) {
      active.got |= 1u << (f.id - 0x181);
      if (active.got == all) active.done = f.ts_us;
    }
  }
  finish(active);
  return json{{"what",
               "candump kernel timestamps of can-rtt's measured cycles: first RPDO1 to the last "
               "TPDO1 answering that cycle's SYNC"},
              {"cycles_in_window", in_window},
              {"incomplete", incomplete},
              {"excluded_after_incomplete", excluded},
              {"rtt_us", stats(rtt)},
              {"send_span_us", stats(send_span)},
              {"response_us", stats(response)}};
}

// cangen bursts of `burst` requests (id 0x77) echoed by canfdtest's DUT (id 0x78). The DUT
// sleeps 3 ms after every 27th frame it echoes (by design, "to force interlacing"); a burst
// during which that sleep may have run is excluded and counted.
json echo_from_log(const std::vector<Frame>& log, std::size_t burst, double slack_us) {
  std::vector<std::int64_t> req, echo;
  for (const Frame& f : log) {
    if (f.id == 0x77) req.push_back(f.ts_us);
    if (f.id == 0x78) echo.push_back(f.ts_us);
  }
  const std::size_t n = std::min(req.size(), echo.size()) / burst;
  std::vector<double> rtt, first_echo;
  std::size_t excluded = 0;
  constexpr std::size_t kDutWait = 27;
  constexpr double kDutSleepUs = 3000.0;
  for (std::size_t b = 0; b < n; ++b) {
    const std::size_t first = b * burst, last = first + burst - 1;
    bool hit = false;
    // Sleep after echo s (s + 1 a multiple of 27), from the bursts that could still reach here.
    const std::size_t from = first >= 2 * kDutWait ? first - 2 * kDutWait : 0;
    for (std::size_t s = from; s < last && !hit; ++s) {
      if ((s + 1) % kDutWait != 0) continue;
      const double begin = static_cast<double>(echo[s]);
      hit = begin < static_cast<double>(echo[last]) &&
            begin + kDutSleepUs + slack_us > static_cast<double>(req[first]);
    }
    if (hit) {
      ++excluded;
      continue;
    }
    rtt.push_back(static_cast<double>(echo[last] - req[first]));
    first_echo.push_back(static_cast<double>(echo[first] - req[first]));
  }
  return json{
      {"what", "candump kernel timestamps: cangen burst of " + std::to_string(burst) +
                   " frames (id 077), each echoed by canfdtest's DUT (id 078): first request to "
                   "the last echo"},
      {"requests", req.size()},
      {"echoes", echo.size()},
      {"bursts", n},
      {"excluded_dut_sleep", excluded},
      {"dut_sleep_slack_us", slack_us},
      {"rtt_us", stats(rtt)},
      {"first_echo_us", stats(first_echo)}};
}

// cangen bursts of `burst` frames, nobody answering: first to last frame of each burst.
json oneway_from_log(const std::vector<Frame>& log, std::size_t burst) {
  std::vector<std::int64_t> ts;
  for (const Frame& f : log)
    if (f.id == 0x77) ts.push_back(f.ts_us);
  const std::size_t n = ts.size() / burst;
  std::vector<double> span, period;
  for (std::size_t b = 0; b < n; ++b) {
    span.push_back(static_cast<double>(ts[b * burst + burst - 1] - ts[b * burst]));
    if (b > 0) period.push_back(static_cast<double>(ts[b * burst] - ts[(b - 1) * burst]));
  }
  return json{{"what", "candump kernel timestamps: cangen burst of " + std::to_string(burst) +
                           " frames, nobody answering: first to last frame"},
              {"frames", ts.size()},
              {"bursts", n},
              {"span_us", stats(span)},
              {"burst_period_us", stats(period)}};
}

double num(const json& j, const char* a, const char* b) {
  if (!j.contains(a) || !j[a].contains(b) || !j[a][b].is_number()) return 0;
  return j[a][b].get<double>();
}

}  // namespace

int main(int argc, char** argv) {
  std::map<std::string, std::string> a;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    if (k.rfind("--", 0) != 0) break;
    a[k.substr(2)] = argv[i + 1];
  }
  if (!a.count("dir") || !a.count("out")) {
    std::fprintf(stderr,
                 "usage: arcsym_bench_can_report --dir DIR --out FILE.json [--echo-burst 7] "
                 "[--oneway-burst 13] [--dut-sleep-slack-us 1000]\n");
    return 2;
  }
  const std::string dir = a["dir"];
  const std::size_t echo_burst = a.count("echo-burst") ? std::stoul(a["echo-burst"]) : 7;
  const std::size_t oneway_burst = a.count("oneway-burst") ? std::stoul(a["oneway-burst"]) : 13;
  const double slack = a.count("dut-sleep-slack-us") ? std::stod(a["dut-sleep-slack-us"]) : 1000;

  json out;
  out["what"] =
      "SocketCAN round trip per cycle inside the Linux target (qemu TCG, no KVM): arcsym's "
      "CANopen master against puma-drives on vcan0, and can-utils baselines, one boot";
  out["caveat"] =
      "qemu without KVM emulates the CPU in software: these are not real-time latencies of "
      "anything; only ratios within this boot mean something, and those loosely";
  {
    std::ifstream g(dir + "/guest.txt");
    json guest = json::object();
    std::string line;
    while (std::getline(g, line)) {
      const auto eq = line.find('=');
      if (eq != std::string::npos) guest[line.substr(0, eq)] = line.substr(eq + 1);
    }
    out["guest"] = guest;
  }

  // can-rtt's own figures of one phase: NAME.json and NAME-samples.txt.
  auto master_phase = [&](const std::string& name, json& raw) {
    std::ifstream mf(dir + "/" + name + ".json");
    raw = json::parse(mf, nullptr, false);
    if (raw.is_discarded()) return json{{"status", name + ".json missing or unreadable"}};
    std::vector<double> urtt, usend, upre;
    read_samples(dir + "/" + name + "-samples.txt", urtt, usend, upre);
    const double period_us = raw.value("cycle_ns", 0.0) / 1e3;
    const auto over =
        std::count_if(urtt.begin(), urtt.end(), [&](double x) { return x > period_us; });
    return json{{"what",
                 "can-rtt (CanopenMaster::cycle over SocketCAN), CLOCK_MONOTONIC in the master: "
                 "the write() of the cycle's first frame to the read of the last drive's TPDO1 "
                 "(send_us: the cycle's writes; pre_us: cycle() before its first write)"},
                {"cycles", raw.value("cycles", 0)},
                {"timeouts", raw.value("timeouts", 0)},
                {"excluded_after_timeout", raw.value("excluded_after_timeout", 0)},
                {"cycle_ns", raw.value("cycle_ns", 0)},
                {"drives", raw.value("drives", 0)},
                {"late_wakeups", raw.value("late_wakeups", 0)},
                {"skipped_while_waiting", raw.value("skipped_while_waiting", 0)},
                {"rtt_over_period", over},
                {"rtt_us", stats(urtt)},
                {"send_us", stats(usend)},
                {"pre_us", stats(upre)},
                {"can_rtt", raw}};
  };
  json mj, lj;
  out["master_user"] = master_phase("master", mj);
  out["master_user"]["candump"] = false;
  out["master_logged_user"] = master_phase("master-logged", lj);
  out["master_logged_user"]["candump"] = true;
  if (mj.is_discarded()) {
    std::fprintf(stderr, "can_report: %s/master.json missing or unreadable\n", dir.c_str());
    return 1;
  }

  bool ok = false;
  const auto mlog = read_candump(dir + "/master.log", ok);
  if (ok && !lj.is_discarded()) {
    const auto first_us = lj.value("realtime_first_ns", std::int64_t{0}) / 1000;
    const auto last_us = lj.value("realtime_last_ns", std::int64_t{0}) / 1000;
    out["master_kernel"] = master_from_log(mlog, first_us, last_us, lj.value("drives", 6u));
  } else {
    out["master_kernel"] = json{{"status", "no master.log or master-logged.json"}};
  }
  const auto elog = read_candump(dir + "/echo.log", ok);
  out["echo_kernel"] =
      ok ? echo_from_log(elog, echo_burst, slack) : json{{"status", "no echo.log"}};
  const auto olog = read_candump(dir + "/oneway.log", ok);
  out["oneway_kernel"] =
      ok ? oneway_from_log(olog, oneway_burst) : json{{"status", "no oneway.log"}};

  // Ratios of like-measured figures (candump's kernel timestamps, same boot), per percentile.
  auto ratio = [&](const char* a_key, const char* a_field, const char* b_key, const char* b_field) {
    json r = json::object();
    for (const char* q : {"p50", "p99", "p99_9", "max"}) {
      const double x = num(out[a_key], a_field, q), y = num(out[b_key], b_field, q);
      if (x > 0 && y > 0) r[q] = std::round(x / y * 100.0) / 100.0;
    }
    return r;
  };
  out["ratio_master_kernel_to_echo_kernel"] =
      ratio("master_kernel", "rtt_us", "echo_kernel", "rtt_us");
  out["ratio_master_kernel_to_oneway_span"] =
      ratio("master_kernel", "rtt_us", "oneway_kernel", "span_us");

  std::ofstream(a["out"]) << out.dump(2) << "\n";

  auto row = [&](const char* name, const json& s) {
    if (!s.contains("p50")) {
      std::printf("  %-44s (no samples)\n", name);
      return;
    }
    std::printf("  %-44s %8.1f %8.1f %8.1f %8.1f  (n %zu)\n", name, s["p50"].get<double>(),
                s["p99"].get<double>(), s["p99_9"].get<double>(), s["max"].get<double>(),
                s["count"].get<std::size_t>());
  };
  std::printf("target SocketCAN round trip, us (qemu TCG: not real-time figures)\n");
  std::printf("  %-44s %8s %8s %8s %8s\n", "", "p50", "p99", "p99.9", "max");
  row("master RTT, user space (can-rtt)", out["master_user"].value("rtt_us", json()));
  row("  the same, candump logging", out["master_logged_user"].value("rtt_us", json()));
  row("master RTT, kernel ts (candump)", out["master_kernel"].value("rtt_us", json()));
  row("echo RTT, kernel ts (cangen>canfdtest>candump)", out["echo_kernel"].value("rtt_us", json()));
  row("one-way burst span, kernel ts (cangen>candump)",
      out["oneway_kernel"].value("span_us", json()));
  std::printf("  ratio master/echo (kernel ts): %s\n",
              out["ratio_master_kernel_to_echo_kernel"].dump().c_str());
  std::printf("  ratio master/one-way span (kernel ts): %s\n",
              out["ratio_master_kernel_to_oneway_span"].dump().c_str());
  std::printf(
      "  master: %d of %d cycles longer than the period, %d timeouts; echo bursts excluded for "
      "canfdtest's sleep: %s\n",
      out["master_user"].value("rtt_over_period", 0), out["master_user"].value("cycles", 0),
      out["master_user"].value("timeouts", 0),
      out["echo_kernel"].value("excluded_dut_sleep", json(0)).dump().c_str());
  return 0;
}
