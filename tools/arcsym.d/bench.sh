# help: benchmarks into build/bench: core cycle vs KDL/Eigen, weldctl cycle timing vs cyclictest (bench --help)
# shellcheck shell=bash
#
# Compute: arcsym_bench_cycle (tests/bench) checks that every variant computes the same joint
# rates, then times them per call in one process; callgrind counts instructions per call when
# valgrind is installed. Timing: at each period, cyclictest and then weldctl --bench-cycle, at the
# same period, priority and CPU, each for ARCSYM_BENCH_SECONDS (default 60). Target: one boot of
# the Linux target (qemu TCG) measuring the SocketCAN round trip per cycle of the CANopen master
# (can-rtt against puma-drives) against cangen/canfdtest/candump baselines on the same vcan0.
# Raw figures go to build/bench/*.json, pictures to build/bench/*.png and docs/img/bench-*.png.

bench_usage() {
  cat <<'EOF'
usage: tools/arcsym bench [options]
  --seconds S      seconds per period for cyclictest and for weldctl (default 60,
                   or $ARCSYM_BENCH_SECONDS)
  --quick          5 s per period and fewer compute rounds (a check, not a report)
  --periods "P.."  periods in us (default "1000 250": 1 kHz and 4 kHz)
  --cpu C          CPU of the measured thread (default 1; the drive side gets the other)
  --priority N     SCHED_FIFO priority (default 80; falls back to SCHED_OTHER if refused)
  --config FILE    weldctl.toml for weldctl --bench-cycle: its [cell] (the robot whose cycle is
                   timed), placement and strategy (default: the built-in Puma cell and defaults)
  --no-compute     skip arcsym_bench_cycle
  --no-callgrind   skip the callgrind instruction counts
  --no-timing      skip cyclictest/weldctl
  --no-target      skip the SocketCAN round trip inside the Linux target (qemu, ~1 min)
  --no-weldpath    skip the weldpath simulate timings
  --place          also time weldpath place with its defaults (a minute or more per run)
  --target-cycles N   cycles (and can-utils bursts) per phase in the target (default 2500)
  --target-cycle-ms M cycle period in the target (default 4, the classical-CAN default)
  --target-cpus N     virtual CPUs of the target (default 1; see docs/performance.md)
EOF
}

# The JSON reports no C++ reporter writes (callgrind, weldpath, machine, "not measured").
bench_report() { python3 "$ARCSYM_ROOT/tests/bench/bench_report.py" "$@"; }

bench_compute() {
  local out=$1 exe=$2 rounds=$3
  log "bench: compute benchmark (agreement check, then ${rounds} rounds x 256 states per variant)"
  local rc=0
  "$exe" --rounds "$rounds" --json "$out/cycle.json" --hist "$out/cycle-hist.dat" \
    --benchmark_out="$out/cycle-gbench.json" --benchmark_out_format=json \
    --benchmark_min_time=0.2 | tee "$out/cycle.txt" || rc=$?
  [ "$rc" -eq 0 ] || die "bench: arcsym_bench_cycle failed (exit $rc; 3 = variants disagree, nothing timed)"
}

bench_callgrind() {
  local out=$1 exe=$2
  if ! command -v valgrind >/dev/null; then
    log "bench: valgrind not installed: no instruction counts (apt-get install valgrind)"
    bench_report status --status "valgrind not installed" --out "$out/callgrind.json"
    return 0
  fi
  local dir="$out/callgrind" cycles=2560 v
  local variants=(arcsym before.arcsym kdl_pinv_nso eigen_cod eigen_svd arcsym_six arcsym_joints)
  rm -rf "$dir" && mkdir -p "$dir"
  log "bench: callgrind instruction counts ($cycles calls per variant)"
  for v in "${variants[@]}"; do
    valgrind --tool=callgrind --instr-atstart=no --callgrind-out-file="$dir/$v.%p" \
      "$exe" --callgrind "$v" --cycles "$cycles" >"$dir/$v.log" 2>&1 ||
      die "bench: callgrind run of $v failed (see $dir/$v.log)"
    case "$v" in
      arcsym | arcsym_six | kdl_pinv_nso)
        # One dump per state: how much the work depends on the input.
        mkdir -p "$dir/$v-per-state"
        valgrind --tool=callgrind --instr-atstart=no --callgrind-out-file="$dir/$v-per-state/cg.%p" \
          "$exe" --callgrind-per-state "$v" >"$dir/$v-per-state.log" 2>&1 ||
          die "bench: callgrind per-state run of $v failed"
        ;;
    esac
  done
  bench_report callgrind --dir "$dir" --calls "$cycles" --variants "${variants[@]}" \
    --out "$out/callgrind.json" || die "bench: the callgrind report failed"
  rm -rf "$dir"/*-per-state "$dir"/*.[0-9]*.[0-9]* 2>/dev/null || true
}

# The offline tools where a user waits: `weldpath simulate` of one 280 s pipe-bride turn (its own
# compute figure and the whole command with CSV and pictures) and, with --place, `weldpath place`
# with its defaults against the same command with the search's plain eq. 8 iteration
# (--search-mixing 0). Repeated, medians, in build/bench/weldpath.json.
bench_weldpath() {
  local out=$1 place=$2 runs=$3
  local w="$ARCSYM_ROOT/build/release/tools/weldpath/weldpath" dir="$out/weldpath" i
  rm -rf "$dir" && mkdir -p "$dir"
  log "bench: weldpath simulate, one 280 s turn at 4 ms, $runs runs"
  local times="$dir/times.txt"
  : >"$times"
  now() { date +%s.%N; }
  # took NAME T0: one line 'NAME SECONDS' for the report.
  took() { awk -v n="$1" -v a="$2" -v b="$(now)" 'BEGIN{printf "%s %.4f\n", n, b-a}' >>"$times"; }
  for i in $(seq "$runs"); do
    local t0
    t0=$(now)
    "$w" simulate --turns 1 --cycle-ms 4 --out "$dir/sim" >"$dir/sim.txt" 2>/dev/null ||
      die "bench: weldpath simulate failed"
    took simulate_whole "$t0"
    sed -n 's/.* simulated in \([0-9.]*\) s$/simulate_compute \1/p' "$dir/sim.txt" >>"$times"
    t0=$(now)
    "$w" simulate --turns 1 --cycle-ms 4 --no-plots --quiet --out "$dir/sim-np" 2>/dev/null ||
      die "bench: weldpath simulate --no-plots failed"
    took simulate_no_plots "$t0"
  done
  if [ "$place" -eq 1 ]; then
    log "bench: weldpath place, defaults, against --search-mixing 0, $runs runs each, in turn"
    for i in $(seq "$runs"); do
      local t0
      t0=$(now)
      "$w" place --quiet --out "$dir/place" >"$dir/place.txt" 2>&1 || true
      took place "$t0"
      t0=$(now)
      "$w" place --quiet --search-mixing 0 --out "$dir/place-plain" >"$dir/place-plain.txt" 2>&1 || true
      took place_plain "$t0"
    done
  fi
  bench_report weldpath --times "$times" --runs "$runs" --out "$out/weldpath.json" ||
    die "bench: the weldpath report failed"
}

# How weldctl can be run for timing: prints the reason when it cannot.
bench_weldctl_missing() {
  local w=$1
  if [ ! -x "$w" ]; then
    echo "build/release/firmware/weldctl does not exist (not built yet, or its sources are not in the tree)"
  elif ! "$w" --help 2>&1 | grep -q -- '--bench-cycle'; then
    echo "weldctl exists but its --help does not list --bench-cycle (no timing mode yet)"
  fi
}

bench_timing() {
  local out=$1 report=$2 seconds=$3 periods=$4 cpu=$5 prio=$6 config=${7:-}
  local weldctl="$ARCSYM_ROOT/build/release/firmware/weldctl"
  command -v cyclictest >/dev/null || die "bench: cyclictest not found (apt-get install rt-tests)"
  local policy="SCHED_FIFO" ct_prio=(-p "$prio")
  if ! chrt -f "$prio" true 2>/dev/null; then
    log "bench: SCHED_FIFO priority $prio refused here: cyclictest and weldctl run SCHED_OTHER"
    policy="SCHED_OTHER"
    ct_prio=(--policy other -p 0)
  else
    log "bench: SCHED_FIFO priority $prio granted"
  fi
  [ "$cpu" -lt "$(nproc)" ] || die "bench: --cpu $cpu but this machine has $(nproc) CPUs"
  local missing
  missing=$(bench_weldctl_missing "$weldctl")
  if [ -n "$missing" ]; then
    log "bench: weldctl cycle timing NOT measured: $missing; running cyclictest alone"
  fi
  local p
  for p in $periods; do
    log "bench: cyclictest at ${p} us for ${seconds} s on CPU $cpu ($policy)"
    cyclictest -m -q -D "$seconds" -i "$p" "${ct_prio[@]}" -a "$cpu" -h 20000 \
      --histfile="$out/cyclictest-$p.hist" --json="$out/cyclictest-$p.raw.json" \
      >"$out/cyclictest-$p.log" 2>&1 || die "bench: cyclictest failed (see $out/cyclictest-$p.log)"
    local wargs=(--weldctl-missing "$missing")
    if [ -z "$missing" ]; then
      local extra=()
      [ -z "$config" ] || extra+=(--config "$config")
      log "bench: weldctl --bench-cycle at ${p} us for ${seconds} s on CPU $cpu"
      local rc=0
      "$weldctl" --bench-cycle --period-us "$p" --duration-s "$seconds" --cpu "$cpu" \
        --priority "$prio" "${extra[@]}" --json "$out/weldctl-$p.json" \
        >"$out/weldctl-$p.log" 2>&1 || rc=$?
      if [ "$rc" -ne 0 ] || [ ! -s "$out/weldctl-$p.json" ]; then
        log "bench: weldctl --bench-cycle failed (exit $rc, see $out/weldctl-$p.log)"
        wargs=(--weldctl-missing "weldctl --bench-cycle exited $rc without JSON (see weldctl-$p.log)")
      else
        wargs=(--weldctl-json "$out/weldctl-$p.json")
      fi
    fi
    "$report" --period-us "$p" --seconds "$seconds" --cpu "$cpu" --priority "$prio" \
      --cyclictest-hist "$out/cyclictest-$p.hist" --cyclictest-json "$out/cyclictest-$p.raw.json" \
      --cyclictest-policy "$policy" "${wargs[@]}" \
      --out "$out/timing-$p.json" --dat "$out/timing-$p.dat" | tee "$out/timing-$p.txt" >&2
  done
}

bench_plots() {
  local out=$1 periods=$2
  command -v gnuplot >/dev/null || { log "bench: gnuplot not found: no pictures"; return 0; }
  local img="$ARCSYM_ROOT/docs/img"
  mkdir -p "$img"
  if [ -s "$out/cycle-hist.dat" ]; then
    gnuplot <<EOF
set terminal pngcairo size 900,480 noenhanced font ",10"
set output "$out/bench-compute.png"
set title "Per-call compute time, one control cycle (arcsym_bench_cycle, $(nproc) CPUs, $(uname -r))"
set logscale x
set logscale y
set xrange [100:100000]
set yrange [1e-6:1]
set xlabel "ns per call (log, 20 bins per decade)"
set ylabel "fraction of calls"
set key top right
set grid
plot for [c=2:6] "$out/cycle-hist.dat" using 1:(column(c) > 0 ? column(c) : 1/0) with steps lw 2 title columnhead(c)
EOF
    cp "$out/bench-compute.png" "$img/bench-compute.png" 2>/dev/null || true
  fi
  local p f hist=() ccdf=() measured
  for p in $periods; do
    f="$out/timing-$p.dat"
    [ -s "$f" ] || continue
    measured=0
    grep -q '"status": "measured"' "$out/timing-$p.json" && measured=1
    hist+=("\"$f\" using 1:(\$2>0?\$2:1/0) with points pt 7 ps 0.35 title \"cyclictest ${p} us\"")
    ccdf+=("\"$f\" using 1:(\$5>0?\$5:1/0) with lines lw 2 title \"cyclictest ${p} us\"")
    if [ $measured -eq 1 ]; then
      hist+=("\"$f\" using 1:(\$3>0?\$3:1/0) with points pt 6 ps 0.45 title \"weldctl wake-up ${p} us\"")
      ccdf+=("\"$f\" using 1:(\$6>0?\$6:1/0) with lines lw 2 title \"weldctl wake-up ${p} us\"")
      ccdf+=("\"$f\" using 1:(\$7>0?\$7:1/0) with lines lw 1 dt 2 title \"weldctl compute ${p} us\"")
    fi
  done
  if [ ${#hist[@]} -gt 0 ]; then
    local jh jc
    jh=$(IFS=,; echo "${hist[*]}")
    jc=$(IFS=,; echo "${ccdf[*]}")
    gnuplot <<EOF
set terminal pngcairo size 1200,480 noenhanced font ",10"
set output "$out/bench-latency.png"
set multiplot layout 1,2 title "Wake-up latency at the same period, priority and CPU, one run ($(nproc) CPUs, $(uname -r))"
set logscale x
set logscale y
set xrange [1:30000]
set grid
set key top right
set xlabel "us (1 us bins)"
set ylabel "fraction of wake-ups per bin"
set title "histogram"
plot $jh
set ylabel "fraction at or above"
set title "tail (complementary CDF)"
set yrange [1e-6:1.5]
plot $jc
unset multiplot
EOF
    cp "$out/bench-latency.png" "$img/bench-latency.png"
  fi
  log "bench: pictures in $out/bench-*.png and docs/img/bench-*.png"
}

# Inside the Linux target, one boot: can-rtt (arcsym_hal's CanopenMaster over SocketCAN) against
# puma-drives on vcan0, and the can-utils baselines (tools/can-rtt/guest/target-can.sh); the host
# side (arcsym_bench_can_report) turns the samples and candump logs into target-can.json.
bench_target_skip() {
  log "bench: target SocketCAN round trip NOT measured: $2"
  bench_report status --status "not measured" --reason "$2" --out "$1/target-can.json"
}

bench_target() {
  local out=$1 cycles=$2 cycle_ms=$3 cpus=$4
  local dir="$out/target-can" report="$ARCSYM_ROOT/build/release/tests/bench/arcsym_bench_can_report"
  if ! cmake --build build/release --target can-rtt puma-drives arcsym_bench_can_report >&2; then
    bench_target_skip "$out" "can-rtt, puma-drives or arcsym_bench_can_report did not build"
    return 0
  fi
  rm -rf "$dir" && mkdir -p "$dir"
  log "bench: target (qemu TCG, $cpus vCPU): $cycles cycles of $cycle_ms ms per phase: cangen one-way, cangen+canfdtest echo, can-rtt+puma-drives without and with candump"
  local rc=0 t0=$SECONDS
  "$ARCSYM_ROOT/tools/arcsym" target-run --cpus "$cpus" --timeout 300 --share "$dir" \
    --file "$ARCSYM_ROOT/tools/can-rtt/guest/target-can.sh" \
    -- sh /files/target-can.sh /share "$cycles" "$cycle_ms" >"$dir/console.txt" 2>&1 || rc=$?
  log "bench: target run took $((SECONDS - t0)) s (exit $rc; its output in $dir/console.txt)"
  if [ "$rc" -ne 0 ] || [ ! -s "$dir/master.json" ]; then
    tail -5 "$dir/console.txt" >&2
    bench_target_skip "$out" "the target run failed (exit $rc, see build/bench/target-can/console.txt)"
    return 0
  fi
  "$report" --dir "$dir" --out "$out/target-can.json" | tee "$out/target-can.txt" >&2 ||
    bench_target_skip "$out" "arcsym_bench_can_report failed on $dir"
}

bench_machine() {
  bench_report machine --root "$ARCSYM_ROOT" --seconds "$2" --out "$1/machine.json"
}

cmd_bench() {
  local seconds=${ARCSYM_BENCH_SECONDS:-60} rounds=${ARCSYM_BENCH_ROUNDS:-600}
  local periods="1000 250" cpu=1 prio=80 config=""
  local do_compute=1 do_callgrind=1 do_timing=1 do_target=1 do_weldpath=1 do_place=0
  local target_cycles=2500 target_cycle_ms=4 target_cpus=1
  while [ $# -gt 0 ]; do
    case "$1" in
      --seconds) seconds=${2:?}; shift ;;
      --quick) seconds=5; rounds=100; target_cycles=500 ;;
      --periods) periods=${2:?}; shift ;;
      --cpu) cpu=${2:?}; shift ;;
      --priority) prio=${2:?}; shift ;;
      --config) config=$(realpath "${2:?}") || die "bench: --config $2: no such file"; shift ;;
      --no-compute) do_compute=0 ;;
      --no-callgrind) do_callgrind=0 ;;
      --no-timing) do_timing=0 ;;
      --no-target) do_target=0 ;;
      --no-weldpath) do_weldpath=0 ;;
      --place) do_place=1 ;;
      --target-cycles) target_cycles=${2:?}; shift ;;
      --target-cycle-ms) target_cycle_ms=${2:?}; shift ;;
      --target-cpus) target_cpus=${2:?}; shift ;;
      -h|--help) bench_usage; return 0 ;;
      *) bench_usage >&2; die "bench: unknown option '$1'" ;;
    esac
    shift
  done
  [ "$(nproc)" -ge 2 ] || log "bench: one CPU only: controller and drive side share it"

  cmd_setup
  log "bench: building release (benchmarks, and weldctl if the tree has it)"
  cmake --preset release >/dev/null
  cmake --build build/release --target arcsym_bench_cycle arcsym_bench_timing_report weldpath ||
    die "bench: building the benchmarks failed"
  if cmake --build build/release --target help 2>/dev/null | grep -q '^weldctl:'; then
    cmake --build build/release --target weldctl || log "bench: weldctl did not build: no cycle timing for it"
  fi

  local out="$ARCSYM_ROOT/build/bench"
  mkdir -p "$out"
  bench_machine "$out" "$seconds"
  local exe="$ARCSYM_ROOT/build/release/tests/bench/arcsym_bench_cycle"
  local report="$ARCSYM_ROOT/build/release/tests/bench/arcsym_bench_timing_report"
  [ $do_compute -eq 0 ] || bench_compute "$out" "$exe" "$rounds"
  [ $do_compute -eq 0 ] || [ $do_callgrind -eq 0 ] || bench_callgrind "$out" "$exe"
  [ $do_weldpath -eq 0 ] || bench_weldpath "$out" "$do_place" "$([ "$rounds" -ge 600 ] && echo 5 || echo 3)"
  [ $do_timing -eq 0 ] || bench_timing "$out" "$report" "$seconds" "$periods" "$cpu" "$prio" "$config"
  [ $do_target -eq 0 ] || bench_target "$out" "$target_cycles" "$target_cycle_ms" "$target_cpus"
  bench_plots "$out" "$periods"
  bench_report finish --out "$out/machine.json"
  log "bench: raw figures in $out/*.json (cycle.json, cycle-gbench.json, callgrind.json, timing-*.json, target-can.json, machine.json)"
}
