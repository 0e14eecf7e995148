#!/usr/bin/env python3
"""The benchmark's JSON reports that no C++ reporter writes: callgrind's instruction counts,
weldpath's timings, the machine's description, and a "not measured" record.

`tools/arcsym bench` runs the measurements and hands this program what they left behind (dump
files, a file of timings); the JSON is written here with Python's json module, so a value with
a quote in it or a missing figure cannot make a file no reader accepts. Each subcommand writes
one file (--out) and prints a short summary on stderr.
"""

import argparse
import datetime
import glob
import json
import os
import platform
import statistics
import subprocess
import sys


def write(path, obj):
    with open(path + ".tmp", "w", encoding="utf-8") as f:
        json.dump(obj, f, indent=2)
        f.write("\n")
    os.replace(path + ".tmp", path)


def callgrind_ir(path):
    """The instruction count of one callgrind dump: its 'summary:' line."""
    with open(path, encoding="utf-8", errors="replace") as f:
        for line in f:
            if line.startswith("summary:"):
                return int(line.split()[1])
    raise SystemExit(f"bench_report: {path}: no 'summary:' line (not a callgrind dump?)")


def cmd_callgrind(a):
    variants = {}
    for v in a.variants:
        dumps = sorted(glob.glob(os.path.join(a.dir, f"{v}.*.1")))
        if not dumps:
            raise SystemExit(f"bench_report: no callgrind dump of {v} in {a.dir}")
        entry = {"instructions_per_call": round(callgrind_ir(dumps[0]) / a.calls, 1)}
        states = sorted(glob.glob(os.path.join(a.dir, f"{v}-per-state", "cg.*.*")))
        if states:  # one dump per state: how much the work depends on the input
            irs = sorted(callgrind_ir(s) for s in states)
            entry.update(per_state_min=irs[0], per_state_max=irs[-1], states=len(irs))
        variants[v] = entry
        print(f"  {v}: {entry['instructions_per_call']} instructions per call", file=sys.stderr)
    write(a.out, {"tool": "valgrind --tool=callgrind --instr-atstart=no", "calls": a.calls,
                  "variants": variants})


def median(values):
    return round(statistics.median(values), 4) if values else None


def cmd_weldpath(a):
    times = {}
    with open(a.times, encoding="utf-8") as f:
        for n, line in enumerate(f, 1):
            parts = line.split()
            if len(parts) != 2:
                raise SystemExit(f"bench_report: {a.times}:{n}: expected 'NAME SECONDS'")
            times.setdefault(parts[0], []).append(float(parts[1]))
    compute = median(times.get("simulate_compute", []))
    report = {
        "runs": a.runs,
        "simulate_command": "weldpath simulate --turns 1 --cycle-ms 4 (70,000 cycles, 280 s of weld)",
        "simulate_compute_s_median": compute,
        "simulate_real_time_factor": round(280 / compute) if compute else None,
        "simulate_whole_command_s_median": median(times.get("simulate_whole", [])),
        "simulate_no_plots_s_median": median(times.get("simulate_no_plots", [])),
        "place_command": "weldpath place (defaults) against weldpath place --search-mixing 0",
        "place_s_median": median(times.get("place", [])),
        "place_plain_iteration_s_median": median(times.get("place_plain", [])),
        "loadavg": loadavg(),
    }
    write(a.out, report)
    json.dump(report, sys.stderr, indent=2)
    print(file=sys.stderr)


def loadavg():
    with open("/proc/loadavg", encoding="utf-8") as f:
        return f.read().strip()


def first_line_value(path, key):
    try:
        with open(path, encoding="utf-8") as f:
            for line in f:
                if line.startswith(key):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return ""


def read_text(path):
    try:
        with open(path, encoding="utf-8") as f:
            return f.read().strip()
    except OSError:
        return ""


def virtualization():
    if "hypervisor" not in first_line_value("/proc/cpuinfo", "flags").split():
        return "none"
    try:
        kind = subprocess.run(["systemd-detect-virt"], capture_output=True, text=True,
                              check=False).stdout.strip()
    except OSError:
        kind = ""
    return f"hypervisor flag set ({kind or 'guest'})"


def git_commit(root):
    try:
        return subprocess.run(["git", "-C", root, "rev-parse", "--short", "HEAD"],
                              capture_output=True, text=True, check=False).stdout.strip()
    except OSError:
        return ""


def cmd_machine(a):
    write(a.out, {
        "nproc": os.cpu_count(),
        "model_name": first_line_value("/proc/cpuinfo", "model name"),
        "kernel": platform.release(),
        "kernel_version": platform.version(),
        "virtualization": virtualization(),
        "clocksource": read_text("/sys/devices/system/clocksource/clocksource0/current_clocksource"),
        "git_commit": git_commit(a.root),
        "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "loadavg_at_start": loadavg(),
        "timing_seconds_per_period": a.seconds,
    })


def cmd_finish(a):
    with open(a.out, encoding="utf-8") as f:
        machine = json.load(f)
    machine["loadavg_at_end"] = loadavg()
    write(a.out, machine)


def cmd_status(a):
    obj = {"status": a.status}
    if a.reason:
        obj["reason"] = a.reason
    write(a.out, obj)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="command", required=True)
    c = sub.add_parser("callgrind", help="instructions per call from callgrind dumps")
    c.add_argument("--dir", required=True, help="the dumps: VARIANT.PID.1, VARIANT-per-state/cg.*")
    c.add_argument("--calls", type=int, required=True, help="calls per variant's whole-run dump")
    c.add_argument("--variants", nargs="+", required=True)
    c.add_argument("--out", required=True)
    c.set_defaults(run=cmd_callgrind)
    w = sub.add_parser("weldpath", help="medians of weldpath's timings")
    w.add_argument("--times", required=True, help="lines 'NAME SECONDS', one per run")
    w.add_argument("--runs", type=int, required=True)
    w.add_argument("--out", required=True)
    w.set_defaults(run=cmd_weldpath)
    m = sub.add_parser("machine", help="what the numbers were measured on")
    m.add_argument("--root", required=True, help="the checkout (its commit is recorded)")
    m.add_argument("--seconds", type=int, required=True, help="timing seconds per period")
    m.add_argument("--out", required=True)
    m.set_defaults(run=cmd_machine)
    f = sub.add_parser("finish", help="add the load average at the end to machine.json")
    f.add_argument("--out", required=True)
    f.set_defaults(run=cmd_finish)
    s = sub.add_parser("status", help="a record of what was not measured, and why")
    s.add_argument("--status", required=True)
    s.add_argument("--reason", default="")
    s.add_argument("--out", required=True)
    s.set_defaults(run=cmd_status)
    a = p.parse_args()
    a.run(a)


if __name__ == "__main__":
    main()
