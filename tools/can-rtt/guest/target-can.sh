#!/bin/sh
# Inside the Linux target, one boot: the SocketCAN round trip of arcsym's CANopen master against
# puma-drives on vcan0, and two can-utils baselines on the same vcan0, all logged by candump with
# kernel timestamps. tools/arcsym bench runs it; arcsym_bench_can_report reads what it writes.
#
#   sh target-can.sh OUTDIR CYCLES CYCLE_MS
#
# 1. one-way: cangen bursts of 13 frames (one cycle's worth: 6 RPDO1 + SYNC + 6 TPDO1) every
#    CYCLE_MS, nobody answering          -> oneway.log
# 2. echo: cangen bursts of 7 frames (RPDO1s + SYNC) every CYCLE_MS, canfdtest's DUT echoing
#    each one                            -> echo.log
# 3. master: can-rtt (arcsym_hal's CanopenMaster over SocketCAN) at CYCLE_MS against
#    puma-drives, 6 drives, no candump   -> master.json, master-samples.txt
# 4. the same with candump logging       -> master.log, master-logged.json, ...-samples.txt
# With two or more CPUs the sender (cangen, can-rtt) runs on CPU 1, the answering side
# (canfdtest, puma-drives) and candump on CPU 0. Every process runs SCHED_OTHER: busybox has no
# chrt and can-utils do not raise their own priority, so the master does not either.
set -eu
out=${1:-/share}
cycles=${2:-2500}
ms=${3:-4}
tmp=/tmp/target-can
mkdir -p "$tmp" "$out"

{
  echo "kernel=$(uname -r)"
  echo "nproc=$(nproc)"
  echo "cycles=$cycles"
  echo "cycle_ms=$ms"
  echo "uptime_at_start=$(cut -d' ' -f1 /proc/uptime)"
} >"$out/guest.txt"

if [ "$(nproc)" -ge 2 ]; then
  send="taskset -c 1" answer="taskset -c 0" observe="taskset -c 0"
else
  send="" answer="" observe=""
fi
frames='-I 77 -L 8 -D 0001020304050607' # what canfdtest's DUT checks: id 077, 8 bytes, 00 01 ..

echo "target-can: one-way, cangen bursts of 13 frames every $ms ms, $cycles bursts"
# shellcheck disable=SC2086 # $observe, $answer, $send and $frames are word lists
$observe candump -L vcan0 >"$tmp/oneway.log" &
dump=$!
sleep 0.2
# shellcheck disable=SC2086
$send cangen vcan0 -g "$ms" -c 13 $frames -n $((13 * cycles))
sleep 0.2
kill "$dump"
wait "$dump" || true

echo "target-can: echo, cangen bursts of 7 frames every $ms ms echoed by canfdtest, $cycles bursts"
# shellcheck disable=SC2086
$observe candump -L vcan0 >"$tmp/echo.log" &
dump=$!
# shellcheck disable=SC2086
$answer canfdtest vcan0 >/dev/null 2>&1 &
dut=$!
sleep 0.2
# shellcheck disable=SC2086
$send cangen vcan0 -g "$ms" -c 7 $frames -n $((7 * cycles))
sleep 0.3
kill "$dut" "$dump"
wait "$dut" || true
wait "$dump" || true

rc=0
# master PHASE LOG: can-rtt against puma-drives; with LOG=1 candump logs the bus meanwhile.
master() {
  name=$1
  echo "target-can: $name, can-rtt against puma-drives, $cycles cycles of $ms ms"
  dump=
  if [ "$2" = 1 ]; then
    # shellcheck disable=SC2086
    $observe candump -L vcan0 >"$tmp/master.log" &
    dump=$!
  fi
  # shellcheck disable=SC2086
  $answer puma-drives --iface vcan0 --nodes 1-6 >"$tmp/$name-drives.log" 2>&1 &
  drives=$!
  sleep 0.3
  # shellcheck disable=SC2086
  $send can-rtt --iface vcan0 --nodes 1-6 --cycle-ms "$ms" --cycles "$cycles" \
    --samples "$out/$name-samples.txt" --json "$out/$name.json" || rc=$?
  sleep 0.1
  kill "$drives" $dump
  wait "$drives" || true
  [ -z "$dump" ] || wait "$dump" || true
}
master master 0
master master-logged 1

echo "uptime_at_end=$(cut -d' ' -f1 /proc/uptime)" >>"$out/guest.txt"
cp "$tmp"/*.log "$out/"
exit "$rc"
