#!/usr/bin/env python3
"""Render the latest measurements under build/ as Markdown: one page per kind and an index.

The measuring commands (tools/arcsym bench, soak, faults, fuzz, mutate) leave their figures in
build/bench, build/soak, build/faults, build/fuzz and build/mutate. This program reads what is
there and writes <out>/<kind>.md and <out>/index.md. Every page names the files its figures come
from and when each was written (and the commit, where the run recorded one); a measurement with
no file is reported as not run yet, with the command that makes it. It measures nothing and
writes nothing outside <out>. Standard library only.
"""

import argparse
import datetime
import glob
import json
import os
import re
import sys


class Unreadable(Exception):
    """A measurement's file exists but cannot be read as what its command writes."""


def written(path):
    t = datetime.datetime.fromtimestamp(os.path.getmtime(path), datetime.timezone.utc)
    return t.strftime("%Y-%m-%d %H:%M UTC")


def read_text(path):
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            return f.read().strip()
    except OSError:
        return ""


def load_json(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        raise Unreadable(f"{path}: {e}") from e


def num(x, digits=0):
    """A figure as the docs write it: thousands separated, `digits` decimals; '-' when absent."""
    if x is None or isinstance(x, bool):
        return "-" if x is None else str(x).lower()
    if isinstance(x, str):
        return x
    return f"{x:,.{digits}f}"


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return out


class Page:
    """One kind of measurement: its sources, the command that makes it, and its body."""

    def __init__(self, build, name, title, command, expect):
        self.build, self.name, self.title, self.command = build, name, title, command
        self.expect = expect  # the file (or pattern) the command writes, relative to build/
        self.sources = []  # (path relative to build/, when written, note)
        self.body = []
        self.status = "not run yet"

    def rel(self, path):
        return os.path.relpath(path, self.build)

    def source(self, path, note=""):
        self.sources.append((self.rel(path), written(path), note))

    def lines(self):
        out = [f"# {self.title}", ""]
        if self.status == "not run yet":
            out += [f"**Not run yet**: there is no `build/{self.expect}`. "
                    f"`{self.command}` makes it.", ""]
        else:
            out += [f"Made by `{self.command}`. From:", ""]
            for rel, when, note in self.sources:
                out.append(f"- `build/{rel}`, written {when}{'; ' + note if note else ''}"
                           if when else f"- `build/{rel}`{'; ' + note if note else ''}")
            out.append("")
        return out + self.body


def bench_run(build, path):
    """The commit and start of the bench run that wrote `path`, from build/bench/machine.json."""
    m = os.path.join(build, "bench", "machine.json")
    if not os.path.exists(m):
        return "commit not recorded (no bench/machine.json)"
    try:
        machine = load_json(m)
        start = datetime.datetime.strptime(machine["date"], "%Y-%m-%dT%H:%M:%SZ").replace(
            tzinfo=datetime.timezone.utc).timestamp()
    except (Unreadable, KeyError, ValueError):
        return "commit not recorded (bench/machine.json unreadable)"
    if os.path.getmtime(path) + 1 < start:
        return (f"commit not recorded (older than the last bench run, of commit "
                f"{machine.get('git_commit', '?')})")
    return (f"commit {machine.get('git_commit') or '?'}, bench run started {machine['date']}, "
            f"load average {machine.get('loadavg_at_start', '?')} at its start")


def not_measured(page, obj, path):
    """Bench's record of a part it skipped: {"status": "not measured", "reason": ...}."""
    if isinstance(obj, dict) and "status" in obj and len(obj) <= 2:
        page.source(path, bench_run(page.build, path))
        page.status = "not measured"
        page.body += [f"**Not measured** in that run: {obj.get('reason') or obj['status']}.", ""]
        return True
    return False


def render_cycle(page):
    path = os.path.join(page.build, "bench", "cycle.json")
    if not os.path.exists(path):
        return
    j = load_json(path)
    page.source(path, bench_run(page.build, path))
    page.status = "measured"
    variants = j.get("variants") or []
    if not variants:
        raise Unreadable(f"{path}: no variants")
    b = page.body
    b += [f"Per call, ns: {num(j.get('rounds'))} rounds x {num(j.get('states'))} path states per "
          f"variant; every sample includes the timer pair ({num(j.get('timer_overhead_ns'))} ns "
          "median). Ratio = variant median / arcsym median.", ""]
    rows = [[v["name"], num(v.get("median")), num(v.get("p99")), num(v.get("p99_9")),
             num(v.get("max")), num(v.get("ratio_to_arcsym_median"), 2),
             num(v.get("ratio_to_arcsym_median_net_of_timer"), 2)] for v in variants]
    b += table(["variant", "median", "p99", "p99.9", "max", "ratio", "ratio net of timer"], rows)
    b.append("")
    loops = j.get("closed_loop") or []
    if loops:
        b += ["The cycle in a closed loop (one whole turn, each cycle fed the one before's "
              "joints), ns per cycle:", ""]
        b += table(["variant", "cycles", "min", "median", "real-time factor"],
                   [[c["name"], num(c.get("cycles")), num(c.get("min_ns_per_cycle"), 1),
                     num(c.get("median_ns_per_cycle"), 1), num(c.get("real_time_factor"))]
                    for c in loops])
        b.append("")
    cg = os.path.join(page.build, "bench", "callgrind.json")
    if os.path.exists(cg):
        c = load_json(cg)
        page.source(cg, bench_run(page.build, cg))
        if "variants" in c:
            b += ["Instructions per call (callgrind):", ""]
            b += table(["variant", "instructions per call", "per state, min..max"],
                       [[k, num(v.get("instructions_per_call"), 1),
                         f"{num(v['per_state_min'])}..{num(v['per_state_max'])}"
                         if "per_state_min" in v else ""]
                        for k, v in c["variants"].items()])
        else:
            b.append(f"Instructions per call: not measured ({c.get('status', '?')}).")
        b.append("")
    gb = os.path.join(page.build, "bench", "cycle-gbench.json")
    if os.path.exists(gb):
        g = load_json(gb)
        page.source(gb, bench_run(page.build, gb))
        means = [f"{x['name']} {num(x.get('cpu_time'))} {x.get('time_unit', 'ns')}"
                 for x in g.get("benchmarks", []) if x.get("run_type", "iteration") == "iteration"]
        b += ["Google Benchmark's mean CPU time per call: " + (", ".join(means) or "none") + ".",
              ""]


def render_weldpath(page):
    path = os.path.join(page.build, "bench", "weldpath.json")
    if not os.path.exists(path):
        return
    j = load_json(path)
    if not_measured(page, j, path):
        return
    page.source(path, bench_run(page.build, path))
    page.status = "measured"

    def secs(key, digits, absent="not in that run (bench --place)"):
        return f"{num(j[key], digits)} s" if j.get(key) is not None else absent

    rows = [
        ["simulate's compute figure (`simulated in`)", secs("simulate_compute_s_median", 3, "-"),
         f"{num(j.get('simulate_real_time_factor'))}x real time"],
        ["the whole simulate command, CSV and pictures",
         secs("simulate_whole_command_s_median", 3, "-"), ""],
        ["simulate --no-plots", secs("simulate_no_plots_s_median", 3, "-"), ""],
        ["weldpath place, defaults", secs("place_s_median", 1), ""],
        ["weldpath place --search-mixing 0", secs("place_plain_iteration_s_median", 1), ""],
    ]
    page.body += [f"{j.get('simulate_command', 'weldpath simulate')}; medians of "
                  f"{num(j.get('runs'))} runs; load average at the end {j.get('loadavg', '?')}.",
                  ""]
    page.body += table(["what", "median", ""], rows) + [""]


def render_timing(page):
    files = sorted(glob.glob(os.path.join(page.build, "bench", "timing-*.json")),
                   key=lambda p: -float(re.sub(r"\D", "", os.path.basename(p)) or 0))
    if not files:
        return
    page.status = "measured"
    for path in files:
        j = load_json(path)
        page.source(path, bench_run(page.build, path))
        ct, w = j.get("cyclictest") or {}, j.get("weldctl") or {}
        wl = w.get("wakeup_latency") or {}
        b = page.body
        b += [f"## {num(j.get('period_us'))} us ({num(j.get('rate_hz'))} Hz), "
              f"{num(j.get('seconds'))} s, CPU {j.get('cpu', '?')}", ""]
        rows = [["wake-ups", num(ct.get("count")), num(wl.get("count"))]]
        for q, label in (("p50_us", "wake-up p50"), ("p99_us", "wake-up p99"),
                         ("p99_9_us", "wake-up p99.9"), ("max_us", "wake-up max")):
            rows.append([label, num(ct.get(q)), num(wl.get(q))])
        cp = w.get("compute_time") or {}
        rows.append(["compute p50 / p99 / max", "",
                     f"{num(cp.get('p50_us'))} / {num(cp.get('p99_us'))} / {num(cp.get('max_us'))}"
                     if cp else "-"])
        rows.append(["late by a period or more / overruns", num(ct.get("late_by_a_period_or_more")),
                     num(w.get("overruns"))])
        b += table(["us", "cyclictest", "weldctl"], rows) + [""]
        if w.get("status") != "measured":
            b += [f"weldctl: {w.get('status', '?')}: {w.get('reason', '')}".rstrip(": "), ""]
        t = j.get("targets") or {}
        if t:
            b += [f"Targets: p99 ratio {num(t.get('p99_ratio'), 2)} (within 1.2x: "
                  f"{num(t.get('p99_within_1_2x'))}), max ratio {num(t.get('max_ratio'), 2)} "
                  f"(within 1.2x: {num(t.get('max_within_1_2x'))}).", ""]


def render_target_can(page):
    path = os.path.join(page.build, "bench", "target-can.json")
    if not os.path.exists(path):
        return
    j = load_json(path)
    if not_measured(page, j, path):
        return
    page.source(path, bench_run(page.build, path))
    page.status = "measured"
    page.body += ["qemu without KVM: these are not latencies a robot would see; compare the "
                  "master with can-utils in the same boot only.", ""]
    rows = []
    for key, label, field in (
            ("master_user", "master RTT, user space", "rtt_us"),
            ("master_logged_user", "master RTT, user space, candump logging", "rtt_us"),
            ("master_kernel", "master RTT, kernel timestamps", "rtt_us"),
            ("echo_kernel", "echo RTT, kernel timestamps", "rtt_us"),
            ("oneway_kernel", "one-way burst span", "span_us")):
        s = (j.get(key) or {}).get(field)
        if s:
            rows.append([label, num(s.get("p50")), num(s.get("p99")), num(s.get("p99_9")),
                         num(s.get("max")), num(s.get("count"))])
        else:
            rows.append([label, (j.get(key) or {}).get("status", "absent"), "", "", "", ""])
    page.body += table(["us", "p50", "p99", "p99.9", "max", "n"], rows) + [""]
    for key in ("ratio_master_kernel_to_echo_kernel", "ratio_master_kernel_to_oneway_span"):
        r = j.get(key)
        if isinstance(r, dict):
            page.body.append(f"- {key.replace('_', ' ')}: " +
                             ", ".join(f"{q} {num(v, 2)}" for q, v in r.items()))
    page.body.append("")


def render_soak(page):
    d = os.path.join(page.build, "soak")
    path = os.path.join(d, "timing.json")
    raw = os.path.join(d, "weldctl.json")
    if not os.path.exists(path):
        return
    j = load_json(path)
    page.source(path, "commit not recorded by soak")
    page.status = "measured"
    w, ct = j.get("weldctl") or {}, j.get("cyclictest") or {}
    extra = {}
    if os.path.exists(raw):
        extra = load_json(raw)
        page.source(raw)
    wl, cl, cp = w.get("wakeup_latency") or {}, ct, w.get("compute_time") or {}
    rows = [
        ["cycles / wake-ups", num(extra.get("cycles", w.get("cycles"))), num(cl.get("count"))],
        ["heap allocations during the cycle", num(extra.get("heap_allocations",
                                                            w.get("heap_allocations"))), ""],
        ["state at the end (last stop)", f"{extra.get('state', w.get('state', '-'))} "
         f"({extra.get('last_stop', w.get('last_stop', '-'))})", ""],
        ["wake-up p50 / p99 / p99.9 / max, us",
         " / ".join(num(wl.get(q)) for q in ("p50_us", "p99_us", "p99_9_us", "max_us")),
         " / ".join(num(cl.get(q)) for q in ("p50_us", "p99_us", "p99_9_us", "max_us"))],
        ["compute p50 / p99 / max, us",
         " / ".join(num(cp.get(q)) for q in ("p50_us", "p99_us", "max_us")), ""],
        ["overruns / late by a period or more", num(w.get("overruns")),
         num(cl.get("late_by_a_period_or_more"))],
    ]
    rss = os.path.join(d, "rss.csv")
    if os.path.exists(rss):
        page.source(rss)
        with open(rss, encoding="utf-8") as f:
            kb = [int(r[1]) for r in (line.strip().split(",") for line in f)
                  if len(r) >= 2 and r[0].isdigit() and int(r[0]) >= 10]
        rows.append(["resident memory after 10 s (kB): samples, first, max, growth",
                     f"{len(kb)}, {num(kb[0])}, {num(max(kb))}, {num(max(kb) - kb[0])}"
                     if kb else "no samples", ""])
    page.body += table(["", "weldctl --bench-cycle", "cyclictest"], rows) + [""]


def render_faults(page):
    path = os.path.join(page.build, "faults", "campaign.txt")
    if not os.path.exists(path):
        return
    with open(path, encoding="utf-8", errors="replace") as f:
        text = f.read()
    head = re.search(r"^# (.*)$", text, re.M)
    page.source(path, head.group(1) if head else "commit not recorded")
    m = re.search(r"^faults: (\d+) seeds \((\d+) to (\d+)\), (\d+) cycles, (\d+) failed$",
                  text, re.M)
    if not m:
        raise Unreadable(f"{path}: no summary line 'faults: N seeds (A to B), C cycles, F failed' "
                         "(the campaign did not finish?)")
    page.status = "measured"
    seeds, first, last, cycles, failed = (int(x) for x in m.groups())
    page.body += table(["seeds", "cycles", "failed"],
                       [[f"{num(first)}-{num(last)} ({num(seeds)})", num(cycles), num(failed)]])
    page.body.append("")
    for key in ("faults drawn", "stops", "worst"):
        line = re.search(rf"^{key}: (.*)$", text, re.M)
        if line:
            page.body.append(f"- {key}: {line.group(1)}")
    fails = re.findall(r"^FAIL (.*)$", text, re.M)
    page.body += [f"- failed: {x}" for x in fails] + [""]


def render_fuzz(page):
    d = os.path.join(page.build, "fuzz", "logs")
    logs = sorted(glob.glob(os.path.join(d, "*.log")))
    if not logs:
        return
    page.status = "measured"
    rows, total, newest = [], 0, ""
    for log in logs:
        n = os.path.basename(log)[:-4]
        with open(log, encoding="utf-8", errors="replace") as f:
            text = f.read()
        execs = re.findall(r"^stat::number_of_executed_units: *(\d+)", text, re.M)
        cov = re.findall(r"cov: (\d+)", text)
        secs = re.findall(r"^Done \d+ runs in (\d+) second", text, re.M)
        crashes = os.path.join(page.build, "fuzz", "crashes", n)
        found = len(os.listdir(crashes)) if os.path.isdir(crashes) else 0
        rc = read_text(log[:-4] + ".rc") or "?"
        total += int(execs[-1]) if execs else 0
        rows.append([n, written(log), num(int(execs[-1])) if execs else "?",
                     cov[-1] if cov else "?", secs[-1] if secs else "?", found, rc])
        newest = max(newest, written(log))
    page.sources.append(("fuzz/logs/<harness>.log", newest, "each harness's own time below"))
    page.body += table(["harness", "log written", "executions", "coverage (edges)", "seconds",
                        "findings", "exit"], rows)
    page.body += ["", f"Total executions: {num(total)}. Findings are kept in "
                  "`build/fuzz/crashes/<harness>/`.", ""]


def render_mutation(page):
    path = os.path.join(page.build, "mutate", "report.md")
    if not os.path.exists(path):
        return
    with open(path, encoding="utf-8", errors="replace") as f:
        text = f.read()
    head = re.search(r"^# Mutation score \((.*)\)$", text, re.M)
    page.source(path, f"run of {head.group(1)}" if head else "")
    page.status = "measured"
    page.body += [line for line in text.splitlines() if line.startswith("- ")]
    page.body += ["", f"Each mutant, where it is and what caught it: `build/{page.rel(path)}`.", ""]


# name, title, the command that measures it, the file it writes, the renderer.
KINDS = [
    ("cycle", "Compute: one control cycle", "tools/arcsym bench --no-timing --no-target",
     "bench/cycle.json", render_cycle),
    ("weldpath", "Where people wait: weldpath simulate and place",
     "tools/arcsym bench --no-timing --no-target --place", "bench/weldpath.json",
     render_weldpath),
    ("timing", "Cycle timing: weldctl against cyclictest",
     "tools/arcsym bench --no-compute --no-target", "bench/timing-<period>.json", render_timing),
    ("target-can", "The SocketCAN round trip in the Linux target",
     "tools/arcsym bench --no-compute --no-timing", "bench/target-can.json", render_target_can),
    ("soak", "Soak: 10^6 cycles beside cyclictest", "tools/arcsym soak", "soak/timing.json",
     render_soak),
    ("faults", "The fault campaign", "tools/arcsym faults --seeds 1000", "faults/campaign.txt",
     render_faults),
    ("fuzz", "Fuzzing: the last run of each harness", "tools/arcsym fuzz",
     "fuzz/logs/<harness>.log", render_fuzz),
    ("mutation", "Mutation score", "tools/arcsym mutate --generated 48", "mutate/report.md",
     render_mutation),
]


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--build", default="build", help="where the measurements are (default build)")
    p.add_argument("--out", default=None, help="where the pages go (default BUILD/report)")
    a = p.parse_args()
    build = os.path.abspath(a.build)
    out = os.path.abspath(a.out or os.path.join(build, "report"))
    os.makedirs(out, exist_ok=True)
    index = ["# Measurements", "",
             f"Rendered {datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M UTC} by "
             "`tools/arcsym report` from what the measuring commands left under build/. "
             "Each page names its files and when they were written.", ""]
    rows, bad = [], 0
    for name, title, command, expect, render in KINDS:
        page = Page(build, name, title, command, expect)
        try:
            render(page)
        except (Unreadable, KeyError, TypeError, ValueError) as e:
            page.status = "unreadable"
            page.body += [f"**Unreadable**: {e}. Run `{command}` again.", ""]
            bad += 1
        with open(os.path.join(out, name + ".md"), "w", encoding="utf-8") as f:
            f.write("\n".join(page.lines()).rstrip("\n") + "\n")
        when = max((s[1] for s in page.sources if s[1][:1].isdigit()), default="")
        rows.append([f"[{title}]({name}.md)", page.status, when,
                     f"`{command}`"])
        print(f"report: {name}.md: {page.status}", file=sys.stderr)
    index += table(["measurement", "status", "newest file", "command"], rows) + [""]
    with open(os.path.join(out, "index.md"), "w", encoding="utf-8") as f:
        f.write("\n".join(index))
    print(f"report: {out}/index.md", file=sys.stderr)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
