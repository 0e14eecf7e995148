# help: randomised fault campaign: the real controller against faulting simulated drives (faults --help)
# shellcheck shell=bash
#
# Each seed draws a weld (the pipe-bride at a random speed and start, or a straight seam) and a
# schedule of faults (node silent, TPDO loss, delayed frames, EMCY, bus-off, the transport gone,
# a stalled axis, a host that disconnects or stops reading, a path that underruns), runs the
# real WeldController, supervisor and cycle exchange against hal's simulated drives, and checks
# the invariants after every cycle (tests/unit/faults/fault_campaign.hpp). CI runs 100 seeds
# (ctest faults.campaign); this runs as many as asked, prints the summary and keeps it in
# build/faults/campaign.txt.

faults_usage() {
  cat <<'EOF2'
usage: tools/arcsym faults [--seeds N] [--first S] [--verbose]
  --seeds N    seeds to run (default 1000)
  --first S    first seed (default 1); a failing seed prints the command that reruns it alone
  --verbose    print each seed's weld and schedule
EOF2
}

cmd_faults() {
  local args=() seeds=1000
  while [ $# -gt 0 ]; do
    case "$1" in
      --seeds) seeds=$2; shift 2 ;;
      --first) args+=(--first "$2"); shift 2 ;;
      --verbose) args+=(--verbose); shift ;;
      -h|--help) faults_usage; return 0 ;;
      *) faults_usage >&2; die "faults: unknown argument '$1'" ;;
    esac
  done
  if ! [[ "$seeds" =~ ^[0-9]+$ ]] || [ "$seeds" -lt 1 ]; then die "faults: --seeds must be a positive number"; fi
  cmake --preset release >/dev/null
  cmake --build --preset release --target arcsym_fault_campaign -j"$(nproc)" >&2
  # The output is kept in build/faults/campaign.txt (tools/arcsym report renders it), under a
  # first line that names the run and the commit it ran on.
  local out="$ARCSYM_ROOT/build/faults"
  mkdir -p "$out"
  printf '# tools/arcsym faults --seeds %s%s, commit %s, started %s\n' "$seeds" \
    "${args[*]:+ ${args[*]}}" "$(git -C "$ARCSYM_ROOT" rev-parse --short HEAD 2>/dev/null || echo '?')" \
    "$(date -u +%Y-%m-%dT%H:%M:%SZ)" >"$out/campaign.txt"
  "$ARCSYM_ROOT/build/release/tests/unit/faults/arcsym_fault_campaign" --seeds "$seeds" "${args[@]}" |
    tee -a "$out/campaign.txt"
}
