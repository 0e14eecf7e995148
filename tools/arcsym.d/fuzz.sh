# help: build and run the libFuzzer harnesses: fuzz [--seconds N] [HARNESS...] (default: all, 10 s each)
# The harnesses and their seed corpora are in tests/fuzz/ (corpus/<name>/, dict/<name>.dict); the
# build is the preset `fuzz` (clang-16, ASan + UBSan). What a run finds stays in build/fuzz/:
#   corpus/<name>/    the inputs that reached new coverage (the next run starts from them too)
#   crashes/<name>/   crash-*, timeout-*, oom-*, leak-*: reproduce with build/fuzz/tests/fuzz/fuzz_<name> FILE
#   logs/<name>.log   libFuzzer's output
# Harnesses run side by side, one per CPU. Exits non-zero when any harness found anything.
cmd_fuzz() {
  local seconds=10
  local names=()
  while [ $# -gt 0 ]; do
    case "$1" in
      --seconds) seconds=${2:?--seconds needs a number}; shift 2 ;;
      --seconds=*) seconds=${1#--seconds=}; shift ;;
      -*) die "fuzz: unknown option '$1'" ;;
      *) names+=("$1"); shift ;;
    esac
  done
  local src="$ARCSYM_ROOT/tests/fuzz" out="$ARCSYM_ROOT/build/fuzz"
  local all=() n
  for n in "$src"/corpus/*/; do all+=("$(basename "$n")"); done
  [ ${#names[@]} -gt 0 ] || names=("${all[@]}")
  for n in "${names[@]}"; do
    [ -d "$src/corpus/$n" ] || die "fuzz: no harness '$n' (have: ${all[*]})"
  done
  cmd_setup
  log "fuzz: building (preset fuzz)"
  cmake --preset fuzz >/dev/null
  cmake --build --preset fuzz -j"$(nproc)"
  mkdir -p "$out/logs"
  log "fuzz: ${#names[@]} harnesses, ${seconds} s each, $(nproc) at a time"
  local running=0
  for n in "${names[@]}"; do
    if [ "$running" -ge "$(nproc)" ]; then wait -n || true; running=$((running - 1)); fi
    fuzz_run_one "$n" "$seconds" &
    running=$((running + 1))
  done
  wait || true
  fuzz_report "${names[@]}"
}

# One harness: its work corpus first (new inputs go there), the seeds second.
fuzz_run_one() {
  local n=$1 seconds=$2 src="$ARCSYM_ROOT/tests/fuzz" out="$ARCSYM_ROOT/build/fuzz"
  local dict=()
  [ -f "$src/dict/$n.dict" ] && dict=(-dict="$src/dict/$n.dict")
  rm -rf "$out/crashes/$n"
  mkdir -p "$out/corpus/$n" "$out/crashes/$n"
  LSAN_OPTIONS="suppressions=$src/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}" \
    "$out/tests/fuzz/fuzz_$n" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$out/crashes/$n/" "${dict[@]}" \
    "$out/corpus/$n" "$src/corpus/$n" >"$out/logs/$n.log" 2>&1
  echo $? >"$out/logs/$n.rc"
}

# The table: executions and coverage from each log's final stats, and what was found.
fuzz_report() {
  local out="$ARCSYM_ROOT/build/fuzz" n failed=0 total=0
  printf '%-22s %12s %10s %8s\n' harness executions coverage crashes
  for n in "$@"; do
    local log="$out/logs/$n.log" execs cov found rc
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
    cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | sed 's/cov: //')
    found=$(find "$out/crashes/$n" -type f | wc -l)
    rc=$(cat "$out/logs/$n.rc" 2>/dev/null || echo 1)
    printf '%-22s %12s %10s %8s\n' "$n" "${execs:-?}" "${cov:-?}" "$found"
    total=$((total + ${execs:-0}))
    if [ "$found" -gt 0 ] || [ "$rc" != 0 ]; then failed=1; fi
  done
  printf '%-22s %12s\n' total "$total"
  if [ "$failed" -ne 0 ]; then
    for n in "$@"; do
      local f
      for f in "$out/crashes/$n"/*; do
        [ -e "$f" ] && log "fuzz: $n found $f (reproduce: build/fuzz/tests/fuzz/fuzz_$n $f; log build/fuzz/logs/$n.log)"
      done
      [ "$(cat "$out/logs/$n.rc" 2>/dev/null || echo 1)" = 0 ] || log "fuzz: $n exited non-zero: build/fuzz/logs/$n.log"
    done
    die "fuzz: the harnesses found problems"
  fi
}
