#!/bin/sh
# Inside the target: the fault campaign's handful of seeds on the real stack. Each seed draws
# one fault for the drive emulator (puma-drives --at, over vcan0: a node falls silent, a node
# raises EMCY and faults, a fraction of frames is dropped, TPDOs are delayed) at a random time of
# a weld (weldctl --self-test: the approach, then the streamed pipe-bride), and checks
#   - the verdict: a silent node is a heartbeat loss, an EMCY a drive fault (exit 5, the node
#     named); dropped or delayed frames within the bounds neither fault nor stop the weld (the
#     self-test passes: its deadline is set far beyond any stall of the emulated target, so a
#     seed passes only on the outcome it asks for);
#   - the record: every commanded joint rate within its velocity limit, every change of rate
#     within its acceleration limit while the drives follow (not in fault), the commands held
#     once in fault, the last row in the state the verdict names.
# usage: campaign_guest.sh FIRST_SEED COUNT. Prints "campaign: N seeds, all passed" at the end.
set -u
. /etc/arcsym/emulated-drives.sh
first=${1:-1} count=${2:-3}
# Heartbeat 100 ms, consumer 1 s: the campaign checks what each fault is reported as, not how
# fast; a TCG guest on a loaded host stalls for a few hundred ms at start-up (a master that
# missed a drive's heartbeat for 300 ms at cycle 74 was seen here, load 25 on 2 CPUs).
sed -e 's|^heartbeat_ms = .*|heartbeat_ms = 100|' -e 's|^heartbeat_timeout_ms = .*|heartbeat_timeout_ms = 1000|' \
    -e 's|^max_following_error_rad = .*|max_following_error_rad = 0.1|' \
    /files/weldctl.toml >/tmp/weldctl.toml
home=$(sed -n 's/^theta *= *\[\(.*\)\].*/\1/p' /tmp/weldctl.toml | tr -d ' ')
vmax=$(sed -n 's/^max_velocity *= *\[\(.*\)\].*/\1/p' /tmp/weldctl.toml | tr -d ' ')
amax=$(sed -n 's/^max_acceleration *= *\[\(.*\)\].*/\1/p' /tmp/weldctl.toml | tr -d ' ')
dt=$(sed -n 's/^cycle_ms *= *\([0-9.]*\).*/\1/p' /tmp/weldctl.toml)
[ -n "$dt" ] || dt=4
failed=0
seed=$first
while [ "$seed" -lt $((first + count)) ]; do
  # kind node time param, drawn from the seed.
  # shellcheck disable=SC2046 # four words on purpose
  set -- $(awk -v s="$seed" 'BEGIN { srand(s); k = int(rand() * 4); n = 1 + int(rand() * 6);
    at = 1.0 + rand() * 4.0; p = (k == 2) ? 0.02 + 0.1 * rand() : 2 + int(rand() * 10);
    printf "%d %d %.2f %s\n", k, n, at, p }')
  kind=$1 node=$2 at=$3 param=$4
  case $kind in
    0) cmd="silence $node"; want="controller fault: heartbeat lost" ;;
    1) cmd="fault $node 0x2310"; want="controller fault: drive fault on node $node" ;;
    2) cmd="drop $param"; want="self-test passed" ;;
    *) cmd="delay $param"; want="self-test passed" ;;
  esac
  start_drives /tmp/drives.log --initial-rad "$home" --seed "$seed" --at "$at:$cmd" || exit 1
  weldctl --config /tmp/weldctl.toml --self-test 2 --self-test-deadline 600 --record /tmp/record.csv \
    >/tmp/weldctl.log 2>&1
  rc=$?
  stop_drives
  verdict=$(grep 'self-test' /tmp/weldctl.log | tail -1)
  problems=$(awk -F, -v vmax="$vmax" -v amax="$amax" -v dt="$dt" '
    BEGIN { split(vmax, V, ","); split(amax, A, ","); dt = dt / 1000 }
    NR == 1 { next }
    {
      for (j = 1; j <= 6; j++) {
        th = $(j + 1); r = (n > 0) ? (th - prev[j]) / dt : 0
        if (n > 0 && (r > V[j] * 1.000001 || -r > V[j] * 1.000001))
          printf "cycle %d: joint %d at %.4f rad/s beyond %s; ", n, j, r, V[j]
        if (n > 1 && $16 != "fault" && last != "fault") {
          a = (r - rate[j]) / dt
          if (a > A[j] * 1.000001 || -a > A[j] * 1.000001)
            printf "cycle %d: joint %d accelerates at %.3f rad/s^2 beyond %s; ", n, j, a, A[j]
        }
        if (last == "fault" && th != prev[j]) printf "cycle %d: joint %d moved in fault; ", n, j
        rate[j] = r; prev[j] = th
      }
      last = $16; n++
    }
    END { if (n == 0) printf "empty record; "; print "end=" last }' /tmp/record.csv)
  end=${problems##*end=}
  problems=${problems%end=*}
  ok=1
  case "$verdict" in
    *"$want"*) ;;
    *) ok=0 ;;
  esac
  [ -z "$problems" ] || ok=0
  case $want in "self-test passed") [ "$end" = idle ] || ok=0 ;; *) [ "$end" = fault ] && [ $rc -eq 5 ] || ok=0 ;; esac
  if [ $ok -eq 1 ]; then
    echo "campaign: seed $seed: $cmd at $at s: ok ($verdict; record ends $end)"
  else
    echo "campaign: seed $seed: $cmd at $at s: FAIL: wanted '$want', got '$verdict' (exit $rc), record ends $end; $problems"
    echo "  reproduce: sh /files/campaign_guest.sh $seed 1"
    cat /tmp/weldctl.log /tmp/drives.log
    failed=$((failed + 1))
  fi
  seed=$((seed + 1))
done
[ $failed -eq 0 ] && echo "campaign: $count seeds, all passed" || echo "campaign: $failed of $count seeds failed"
exit 0
