#!/usr/bin/env bash
# tools/report/render.py against a build tree made here: a bench run's cycle.json, weldpath.json
# without --place, a target part bench skipped, a fault campaign's summary, and nothing else.
# Each page must carry the figures of its own file in the right columns, name that file and when
# it was written, and every measurement with no file must be reported as not run, with its
# command; a figure taken from another column, a page that invents figures for a missing run or
# a missing run left silent fails here.
set -euo pipefail
render=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
b=$dir/build
mkdir -p "$b/bench" "$b/faults"
fail() { echo "FAIL: $*" >&2; exit 1; }
# has PAGE TEXT: PAGE contains TEXT (literal) on one line.
has() { grep -qF -- "$2" "$dir/report/$1" || { cat "$dir/report/$1" >&2; fail "$1 lacks: $2"; }; }
hasnt() { ! grep -qF -- "$2" "$dir/report/$1" || { cat "$dir/report/$1" >&2; fail "$1 has: $2"; }; }

cat >"$b/bench/machine.json" <<'J'
{"nproc": 2, "git_commit": "abc1234", "date": "2020-01-01T00:00:00Z", "loadavg_at_start": "1.0 1.0 1.0 1/1 1"}
J
cat >"$b/bench/cycle.json" <<'J'
{"benchmark": "arcsym_bench_cycle", "rounds": 600, "states": 256, "timer_overhead_ns": 29,
 "variants": [
  {"name": "arcsym", "median": 301, "p99": 312, "p99_9": 1500, "max": 90000,
   "ratio_to_arcsym_median": 1.0, "ratio_to_arcsym_median_net_of_timer": 1.0},
  {"name": "kdl_pinv_nso", "median": 5599, "p99": 14000, "p99_9": 30000, "max": 700000,
   "ratio_to_arcsym_median": 18.6013, "ratio_to_arcsym_median_net_of_timer": 20.47}],
 "closed_loop": [{"name": "arcsym", "cycles": 70000, "repetitions": 15, "min_ns_per_cycle": 280.4,
   "median_ns_per_cycle": 283.2, "real_time_factor": 14124.3}]}
J
cat >"$b/bench/weldpath.json" <<'J'
{"runs": 5, "simulate_command": "weldpath simulate --turns 1 --cycle-ms 4",
 "simulate_compute_s_median": 0.022, "simulate_real_time_factor": 12727,
 "simulate_whole_command_s_median": 0.56, "simulate_no_plots_s_median": 0.093,
 "place_s_median": null, "place_plain_iteration_s_median": null, "loadavg": "1.9"}
J
echo '{"status": "not measured", "reason": "the target run failed (exit 3)"}' >"$b/bench/target-can.json"
cat >"$b/faults/campaign.txt" <<'T'
# tools/arcsym faults --seeds 1000, commit def5678, started 2020-01-01T00:00:00Z
faults: 1000 seeds (1 to 1000), 1960791 cycles, 0 failed
faults drawn: node silent 189, TPDO loss 169
stops: path complete 288
worst: band margin 0.0000 rad (inside the limits minus margin), velocity 0.250 of its limit
T

python3 "$render" --build "$b" --out "$dir/report" 2>"$dir/stderr" || fail "render exited $?: $(cat "$dir/stderr")"
for p in index cycle weldpath timing target-can soak faults fuzz mutation; do
  [ -s "$dir/report/$p.md" ] || fail "no $p.md"
done

# The figures of the file, each in its own column, and where they came from.
has cycle.md "| arcsym | 301 | 312 | 1,500 | 90,000 | 1.00 | 1.00 |"
has cycle.md "| kdl_pinv_nso | 5,599 | 14,000 | 30,000 | 700,000 | 18.60 | 20.47 |"
has cycle.md "| arcsym | 70,000 | 280.4 | 283.2 | 14,124 |"
has cycle.md "\`build/bench/cycle.json\`, written "
has cycle.md "commit abc1234"
has weldpath.md "0.022 s"
has weldpath.md "12,727x real time"
has weldpath.md "not in that run (bench --place)"
has faults.md "| 1-1,000 (1,000) | 1,960,791 | 0 |"
has faults.md "commit def5678"

# What bench skipped is "not measured", with bench's reason, and has no figures.
has target-can.md "**Not measured** in that run: the target run failed (exit 3)."
hasnt target-can.md "| master RTT"

# What was never run says so, names the command that makes it, and shows no table.
has soak.md "**Not run yet**: there is no \`build/soak/timing.json\`. \`tools/arcsym soak\` makes it."
hasnt soak.md "|"
has timing.md "**Not run yet**"
has timing.md "\`tools/arcsym bench --no-compute --no-target\`"
has fuzz.md "**Not run yet**"
has mutation.md "\`tools/arcsym mutate --generated 48\` makes it."

# The index: every page, its status.
has index.md "| [Compute: one control cycle](cycle.md) | measured |"
has index.md "| [Soak: 10^6 cycles beside cyclictest](soak.md) | not run yet |"
has index.md "| [The SocketCAN round trip in the Linux target](target-can.md) | not measured |"

# A file that is there but cannot be read is not a measurement: reported, and the exit says so.
echo '{"variants": [' >"$b/bench/cycle.json"
if python3 "$render" --build "$b" --out "$dir/report" 2>/dev/null; then
  fail "an unreadable cycle.json rendered with exit 0"
fi
has cycle.md "**Unreadable**"
hasnt cycle.md "| arcsym | 301"
echo "report.render: ok"
