#!/usr/bin/env bash
# The trajectories of `weldpath simulate` are pinned to the bit: a change to the core's cycle
# (FK, Jacobian, LQ, null-space term) or to the simulation loop that moves any value of any cycle
# changes a checksum here. The values were made by the code before the straight-line LQ and the
# FK shortcuts, which were written to give the same bits; a change that means to move them must
# say why, and rerun the tolerance tests, before it changes this file.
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
pin puma-none 83c4126b5c321409 --turns 3 --cycle-ms 40 --strategy none
pin puma-mid ad2e515cdf78a63c --turns 3 --cycle-ms 40 --strategy mid
pin puma-mean 3bf308470a50b7d0 --turns 3 --cycle-ms 40 --strategy mean
pin puma-mid-4ms b6c2828bd3c1e037 --turns 1 --cycle-ms 4 --strategy mid
# Cells given as joint lists (URDF form).
pin irb1600-mid be80430aad057639 --cell "$cells/irb1600-torch.toml" --turns 1 --cycle-ms 40 --strategy mid
pin ur5e-mid 76b0193590818f0b --cell "$cells/ur5e-torch.toml" \
  --placement "$cells/ur5e-torch.pipe-bride.placement.json" --turns 1 --cycle-ms 40 --strategy mid
exit $fail
