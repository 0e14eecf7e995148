#!/usr/bin/env bash
# Host side of a drive-bus target test:
#   run-target-test.sh ROOT SCENARIO ARTIFACT_DIR EXPECT_STATUS [WELDPATH]
# Prepares the share (guest scripts, and for "stream" a shortened pipe-bride turn from
# `weldpath simulate` when WELDPATH is given, else drive-master's own demo motion), boots the
# target with tools/arcsym target-run, then checks the artefacts with check.sh. The artefact
# directory (candump log, program outputs) is kept for inspection.
set -euo pipefail
root=$1 scenario=$2 art=$3 expect=$4 weldpath=${5:-}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)

rm -rf "$art"
mkdir -p "$art"
cp "$here/guest/lib.sh" "$art/lib.sh"
cp "$here/guest/$scenario.sh" "$art/scenario.sh"

if [ "$scenario" = stream ]; then
  # Heartbeat 50 ms / consumer 300 ms rather than the defaults (20 / 60): the qemu guest as a
  # whole stalls for up to ~100 ms when the host is loaded, which must not look like a loss.
  hb="--heartbeat-ms 50 --consumer-ms 300"
  if [ -n "$weldpath" ] && [ -x "$weldpath" ]; then
    "$weldpath" simulate --out "$art/weldpath" --no-plots --quiet
    # A shortened turn: the first 60 s of the path (15001 samples at 4 ms), played 20x faster.
    head -n 15002 "$art/weldpath/trajectory.csv" > "$art/trajectory.csv"
    rm -rf "$art/weldpath"
    echo "--trajectory /share/trajectory.csv --speedup 20 --hold-ms 300 $hb" > "$art/args.txt"
    # The emulated arm starts where the path starts (theta1..theta6 of the first sample).
    sed -n 2p "$art/trajectory.csv" | cut -d, -f2-7 > "$art/initial.txt"
    echo "stream: pipe-bride turn from weldpath simulate, first 60 s at 20x"
  else
    echo "--demo 3 --hold-ms 300 $hb" > "$art/args.txt"
    echo "0,0,0,0,0,0" > "$art/initial.txt"
    echo "stream: weldpath not built; drive-master's own demo motion"
  fi
fi

status=0
"$root/tools/arcsym" target-run --timeout 150 ${ARCSYM_HAL_TARGET_ARGS:-} --share "$art" -- sh /share/scenario.sh || status=$?
if [ "$status" != "$expect" ]; then
  echo "hal target test $scenario: target-run exited with $status, expected $expect" >&2
  exit 1
fi
bash "$here/check.sh" "$scenario" "$art"
