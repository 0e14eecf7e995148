#!/usr/bin/env bash
# The trajectories of `weldpath simulate` are pinned to the bit: a change to the core's cycle
# (FK, Jacobian, LQ, null-space term) or to the simulation loop that moves any value of any cycle
# changes a checksum here. The values were made when the core began to take its joint angles'
# sin and cos from its own code instead of libm (docs/performance.md: the joints moved by at most
# 1.2e-13 rad over ten turns at 4 ms) and the small rotations' angles from its own atan series
# (two of the six moved); the paired LQ was written to give the same bits.
# A change that means to move them must say why, and rerun the tolerance tests, before it changes
# this file.
set -uo pipefail
exe=$1
cells=$2
work=$3
rm -rf "$work" && mkdir -p "$work"
fail=0
pin() {  # pin NAME CHECKSUM ARGS...
  local name=$1 want=$2
  shift 2
  if ! "$exe" simulate --no-plots --quiet --out "$work/$name" "$@" 2>"$work/$name.err"; then
    echo "FAIL: $name: simulate failed: $(cat "$work/$name.err")"
    fail=1
    return
  fi
  local got
  got=$(python3 -c "import json;print(json.load(open('$work/$name/summary.json'))['trajectory_checksum'])")
  if [ "$got" = "$want" ]; then echo "ok: $name $got"; else echo "FAIL: $name: $got, pinned $want"; fail=1; fi
}
# The Puma (DH table, with the virtual joint as its seventh row), all three strategies.
pin puma-none cdc885c6187da7d6 --turns 3 --cycle-ms 40 --strategy none
pin puma-mid cbbf6efff3f1a2bc --turns 3 --cycle-ms 40 --strategy mid
pin puma-mean 964d27df3808a2b2 --turns 3 --cycle-ms 40 --strategy mean
pin puma-mid-4ms b4b75200811d8035 --turns 1 --cycle-ms 4 --strategy mid
# Cells given as joint lists (URDF form).
pin irb1600-mid 94994b209d1a1b03 --cell "$cells/irb1600-torch.toml" --turns 1 --cycle-ms 40 --strategy mid
pin ur5e-mid ac52e1cbff9c658f --cell "$cells/ur5e-torch.toml" \
  --placement "$cells/ur5e-torch.pipe-bride.placement.json" --turns 1 --cycle-ms 40 --strategy mid
exit $fail
