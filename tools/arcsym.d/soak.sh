# help: soak: weldctl's real cycle on simulated drives for 10^6 cycles at 1 kHz beside cyclictest (soak --help)
# shellcheck shell=bash
#
# A bench, not a test (it is not in CI). weldctl --bench-cycle (simulated drives, in-process, no
# CAN) follows the streamed pipe-bride loop (mean-joint strategy, the demo's placement) for N cycles at 1 kHz on one CPU while cyclictest runs
# for the same time at the same period and priority on the other, so both see the same machine.
# Every few seconds weldctl's resident memory (VmRSS, /proc) is sampled. At the end: heap
# allocations during the cycle (weldctl counts them; must be 0), the resident-memory samples
# (first after start-up, min, max, last: flat means max - first stays within a page or two),
# overruns and latency percentiles of both, from the same report the timing bench uses.
# Output in build/soak/: soak.toml (the weld's configuration), weldctl.json/.log,
# cyclictest.hist/.json/.log, rss.csv, timing.json/.dat/.txt (the report), summary.txt;
# tools/arcsym report renders them.

soak_usage() {
  cat <<'EOF'
usage: tools/arcsym soak [--cycles N] [--period-us P] [--cpu C] [--priority N] [--out DIR]
  --cycles N      cycles of weldctl's cycle (default 1000000: 1000 s at 1 kHz)
  --period-us P   cycle period for weldctl and cyclictest (default 1000)
  --cpu C         CPU of weldctl's cycle thread (default 1); cyclictest runs on the other
  --priority N    SCHED_FIFO priority of both (default 80; SCHED_OTHER if refused)
  --out DIR       where the figures go (default build/soak)
EOF
}

cmd_soak() {
  local cycles=1000000 period=1000 cpu=1 prio=80 out="$ARCSYM_ROOT/build/soak"
  while [ $# -gt 0 ]; do
    case "$1" in
      --cycles) cycles=$2; shift 2 ;;
      --period-us) period=$2; shift 2 ;;
      --cpu) cpu=$2; shift 2 ;;
      --priority) prio=$2; shift 2 ;;
      --out) out=$2; shift 2 ;;
      -h|--help) soak_usage; return 0 ;;
      *) soak_usage >&2; die "soak: unknown argument '$1'" ;;
    esac
  done
  if ! [[ "$cycles" =~ ^[0-9]+$ ]] || [ "$cycles" -lt 1000 ]; then die "soak: --cycles must be >= 1000"; fi
  command -v cyclictest >/dev/null || die "soak: cyclictest not found (apt-get install rt-tests)"
  local ncpu ct_cpu
  ncpu=$(nproc)
  [ "$cpu" -lt "$ncpu" ] || die "soak: --cpu $cpu but this machine has $ncpu CPUs"
  ct_cpu=$(( (cpu + 1) % ncpu ))
  cmake --preset release >/dev/null
  cmake --build --preset release --target weldctl weldpath arcsym_bench_timing_report -j"$ncpu" >&2
  local weldctl="$ARCSYM_ROOT/build/release/firmware/weldctl"
  local report="$ARCSYM_ROOT/build/release/tests/bench/arcsym_bench_timing_report"
  mkdir -p "$out"
  # The weld that repeats inside the limits: the mean-joint strategy at the assembly placement
  # weldpath place found, shipped beside the cell (the demo's), its theta_Lambda the theta_bar,
  # at the paper's 280 s per turn (k = 1: the demo's k = 20 at 14 s, time-scaled). The
  # mid-joint default drifts into a joint limit within the first turn.
  "$ARCSYM_ROOT/build/release/tools/weldpath/weldpath" config \
    --from "$ARCSYM_ROOT/firmware/config/weldctl.toml" --out "$out/soak.toml" \
    --placement "$ARCSYM_ROOT/firmware/cells/puma560-torch.pipe-bride.placement.json" \
    --strategy mean --k-null 1 || die "soak: weldpath config failed"
  rm -f "$out"/weldctl.json "$out"/rss.csv "$out"/cyclictest.hist "$out"/cyclictest.json

  local policy="SCHED_FIFO" ct_prio=(-p "$prio")
  if ! chrt -f "$prio" true 2>/dev/null; then
    policy="SCHED_OTHER"
    ct_prio=(--policy other -p 0)
  fi
  # Seconds of the run, rounded up: weldctl's duration is cycles x period; cyclictest's -D counts
  # whole seconds (-l would count loops, but the duration is what both are given).
  local seconds=$(( (cycles * period + 999999) / 1000000 ))
  local duration
  duration=$(awk -v c="$cycles" -v p="$period" 'BEGIN { printf "%.6f", c * p / 1e6 }')
  log "soak: $cycles cycles at $period us (${seconds} s): weldctl on CPU $cpu, cyclictest on CPU $ct_cpu ($policy)"

  cyclictest -m -q -D "$seconds" -i "$period" "${ct_prio[@]}" -a "$ct_cpu" -h 20000 \
    --histfile="$out/cyclictest.hist" --json="$out/cyclictest.json" >"$out/cyclictest.log" 2>&1 &
  local ct_pid=$!
  "$weldctl" --bench-cycle --config "$out/soak.toml" --period-us "$period" --duration-s "$duration" --cpu "$cpu" \
    --priority "$prio" --json "$out/weldctl.json" >"$out/weldctl.log" 2>&1 &
  local w_pid=$!

  # Resident memory every interval (100 samples over the run, at least one a second).
  local interval=$(( seconds / 100 ))
  [ "$interval" -ge 1 ] || interval=1
  local t0 now rss
  t0=$(date +%s)
  printf 's,vmrss_kb,vmhwm_kb\n' >"$out/rss.csv"
  while kill -0 "$w_pid" 2>/dev/null; do
    rss=$(awk '/^VmRSS:/ { r = $2 } /^VmHWM:/ { h = $2 } END { if (r != "") print r "," h }' \
      "/proc/$w_pid/status" 2>/dev/null || true)
    now=$(date +%s)
    [ -z "$rss" ] || printf '%d,%s\n' $((now - t0)) "$rss" >>"$out/rss.csv"
    sleep "$interval"
  done
  local w_rc=0 ct_rc=0
  wait "$w_pid" || w_rc=$?
  wait "$ct_pid" || ct_rc=$?
  if [ "$w_rc" -ne 0 ] || [ ! -s "$out/weldctl.json" ]; then
    die "soak: weldctl --bench-cycle exited $w_rc (see $out/weldctl.log)"
  fi
  [ "$ct_rc" -eq 0 ] || die "soak: cyclictest exited $ct_rc (see $out/cyclictest.log)"

  "$report" --period-us "$period" --seconds "$seconds" --cpu "$cpu" --priority "$prio" \
    --cyclictest-hist "$out/cyclictest.hist" --cyclictest-json "$out/cyclictest.json" \
    --cyclictest-policy "$policy" --weldctl-json "$out/weldctl.json" \
    --out "$out/timing.json" --dat "$out/timing.dat" >"$out/timing.txt"

  # Resident memory: the first sample after 10 s of start-up (the ring, the logger and the first
  # histogram pages are touched by then), then min, max and last.
  local rss_line
  rss_line=$(awk -F, 'NR > 1 && $1 >= 10 { if (first == "") first = $2; if (min == "" || $2 < min) min = $2;
      if ($2 > max) max = $2; last = $2; n++ }
    END { if (n == 0) print "no samples"; else
      printf "%d samples after 10 s: first %d kB, min %d kB, max %d kB, last %d kB, growth %d kB", n, first, min, max, last, max - first }' \
    "$out/rss.csv")
  local heap wcycles overruns state stop
  # weldctl's report read as JSON (a missing key fails here, not as an empty field later).
  IFS='|' read -r heap wcycles overruns state stop < <(python3 -c '
import json, sys
j = json.load(open(sys.argv[1]))
print("|".join(str(j[k]) for k in ("heap_allocations", "cycles", "overruns", "state", "last_stop")))
' "$out/weldctl.json") || die "soak: cannot read $out/weldctl.json"
  {
    printf 'soak: %s cycles at %s us, %s, %s (%d CPUs)\n' "$wcycles" "$period" "$policy" "$(uname -r)" "$ncpu"
    printf 'soak: weldctl: state at the end %s (last stop %s), heap allocations during the cycle %s, overruns %s\n' \
      "$state" "$stop" "$heap" "$overruns"
    printf 'soak: weldctl resident memory: %s\n' "$rss_line"
    grep -v '^\s*$' "$out/timing.txt" | sed 's/^/soak: /'
  } | tee "$out/summary.txt"
  [ "$heap" = "0" ] || die "soak: $heap heap allocations during the cycle (must be 0)"
  [ "$state" = "running" ] || die "soak: the weld did not run to the end (state $state, last stop $stop)"
}
