#!/usr/bin/env bash
# Host-side checks of a drive-bus target run: check.sh SCENARIO ARTIFACT_DIR.
# Reads the candump -L log and the programs' outputs; prints what it verified; exits 1 with a
# reason on the first failed expectation.
set -euo pipefail
scenario=$1
cd "$2"

fail() {
  echo "check $scenario: FAILED: $*" >&2
  exit 1
}
ok() { echo "check $scenario: $*"; }

# field NAME FILE: the number after "NAME " on the result/counters lines of drive-master.
field() { grep -Eo "(^| )$1 [-0-9.]+" "$2" | head -1 | awk '{print $2}'; }

# Final positions within one encoder count on every axis.
check_final_positions() {
  local out=$1 n
  n=$(grep -c '^axis ' "$out" || true)
  [ "$n" = 6 ] || fail "$out reports $n axes, expected 6"
  awk '/^axis /{ d=$10; if (d < -1 || d > 1) { print; bad=1 } } END { exit bad }' "$out" ||
    fail "final actual positions differ from the commanded ones by more than one count"
  ok "final actual = commanded within one count on all six axes"
}

# "axis N ... state S" must hold for the given axes.
check_states() {
  local out=$1 state=$2
  shift 2
  local a
  for a in "$@"; do
    grep -Eq "^axis $a node $a .* state $state" "$out" ||
      fail "axis $a is not in $state: $(grep "^axis $a " "$out")"
  done
  ok "axes $* in $state"
}

# The candump log as "time id data" lines; a log with frames lost by candump is refused.
frames() {
  if grep -q DROPCOUNT candump.log; then
    fail "candump lost frames: $(grep DROPCOUNT candump.log | tail -1)"
  fi
  sed -n 's/^(\([0-9.]*\)) vcan0 \([0-9A-F]*\)#\([0-9A-F]*\)$/\1 \2 \3/p' candump.log; }

case "$scenario" in
  stream)
    [ -s candump.log ] || fail "candump.log missing or empty"
    grep -q '^drive-master: ok' drive-master.out || fail "drive-master did not report ok"
    check_final_positions drive-master.out
    frames > frames.txt
    total=$(wc -l < frames.txt)
    # Only the predefined connection set of nodes 1..6 may appear, and no EMCY.
    bad=$(awk '$2 !~ /^(000|080|18[1-6]|20[1-6]|58[1-6]|60[1-6]|70[1-6])$/' frames.txt | head -3)
    [ -z "$bad" ] || fail "unexpected COB-IDs: $bad"
    nmt=$(awk '$2=="000"' frames.txt | wc -l)
    [ "$nmt" = 12 ] || fail "expected 12 NMT frames (6 reset node + 6 start), got $nmt"
    [ "$(awk '$2=="000" && $3 ~ /^81/' frames.txt | wc -l)" = 6 ] || fail "expected 6 NMT reset node"
    [ "$(awk '$2=="000" && $3 ~ /^01/' frames.txt | wc -l)" = 6 ] || fail "expected 6 NMT start"
    sync=$(awk '$2=="080"' frames.txt | wc -l)
    cycles=$(field cycles drive-master.out)
    [ "$sync" -gt "$cycles" ] || fail "$sync SYNCs for $cycles streamed cycles"
    for n in 1 2 3 4 5 6; do
      r=$(awk -v id="20$n" '$2==id' frames.txt | wc -l)
      t=$(awk -v id="18$n" '$2==id' frames.txt | wc -l)
      q=$(awk -v id="60$n" '$2==id' frames.txt | wc -l)
      s=$(awk -v id="58$n" '$2==id' frames.txt | wc -l)
      h=$(awk -v id="70$n" '$2==id' frames.txt | wc -l)
      [ "$r" = "$sync" ] || fail "node $n: $r RPDO1 for $sync SYNC (one per SYNC expected)"
      [ "$t" -ge $((sync - 1)) ] && [ "$t" -le "$sync" ] || fail "node $n: $t TPDO1 for $sync SYNC"
      [ "$q" = 6 ] && [ "$s" = 6 ] || fail "node $n: $q SDO requests / $s responses, expected 6 / 6"
      [ "$h" -ge 2 ] || fail "node $n: $h heartbeat frames"
      # The last TPDO1 on the wire carries the position drive-master reports as actual.
      last=$(awk -v id="18$n" '$2==id {d=$3} END {print d}' frames.txt)
      pos=$(( 0x${last:10:2}${last:8:2}${last:6:2}${last:4:2} ))
      [ $pos -ge 2147483648 ] && pos=$((pos - 4294967296))
      rep=$(awk -v a="$n" '$1=="axis" && $2==a {print $8}' drive-master.out)
      [ "$pos" = "$rep" ] || fail "node $n: last TPDO1 position $pos, drive-master reported $rep"
    done
    ok "$total frames: 12 NMT, 36 SDO request/response pairs, $sync SYNC, $sync RPDO1 and ~$sync TPDO1 per node, heartbeats; last TPDO1 positions match the report"
    ;;

  silent_node)
    grep -Eq '^fault node 3 heartbeat-lost' drive-master.out || fail "no heartbeat loss reported for node 3"
    others=$(grep '^fault node' drive-master.out | grep -v '^fault node 3 ' || true)
    [ -z "$others" ] || fail "faults reported for healthy nodes: $others"
    # detail = microseconds between node 3's last heartbeat and the detection. The master looks
    # once per cycle, so the bound is consumer time + one cycle + its own worst wake-up lateness.
    silence_us=$(grep -Eo '^fault node 3 heartbeat-lost detail [0-9]+' drive-master.out | awk '{print $6}')
    late_us=$(field late_max_us drive-master.out)
    consumer_us=300000  # guest/silent_node.sh: --consumer-ms 300
    bound=$(awk -v c="$consumer_us" -v l="$late_us" 'BEGIN { printf "%d", c + 4000 + l }')
    [ "$silence_us" -gt "$consumer_us" ] || fail "loss declared after only $silence_us us (< consumer time)"
    [ "$silence_us" -le "$bound" ] || fail "loss detected after $silence_us us > $bound us"
    ok "node 3 loss reported $silence_us us after its last heartbeat (consumer $((consumer_us / 1000)) ms, bound $bound us)"
    grep -Eq '^axis 3 .* LOST' drive-master.out || fail "axis 3 not marked LOST"
    check_states drive-master.out quick-stop-active 1 2 4 5 6
    for n in 1 2 4 5 6; do
      grep -Eq "^node $n .* quick-stop-active" emulator-status.out ||
        fail "emulated node $n is not in quick stop: $(grep "^node $n " emulator-status.out)"
    done
    frames > frames.txt
    # On the wire: node 3's last heartbeat, then quick-stop controlwords (0x0002) to the others.
    t_hb=$(awk '$2=="703" {t=$1} END {print t}' frames.txt)
    t_qs=$(awk '$2 ~ /^20[12456]$/ && $3 ~ /^0200/ {print $1; exit}' frames.txt)
    [ -n "$t_hb" ] && [ -n "$t_qs" ] || fail "no heartbeat of node 3 or no quick-stop RPDO in the log"
    # The quick-stop controlwords go out with the RPDOs of the cycle after the one that saw the
    # loss: one more cycle (4 ms) than the detection bound, plus 1 ms for candump's stamps.
    awk -v a="$t_hb" -v b="$t_qs" -v bound="$bound" 'BEGIN { exit !((b - a) * 1e6 <= bound + 4000 + 1000) }' ||
      fail "quick stop on the wire $(awk -v a="$t_hb" -v b="$t_qs" 'BEGIN{print (b-a)*1e3}') ms after node 3's last heartbeat"
    ok "quick-stop RPDOs on the wire $(awk -v a="$t_hb" -v b="$t_qs" 'BEGIN{printf "%.1f", (b-a)*1e3}') ms after node 3's last heartbeat; the other five drives report Quick Stop Active"
    ;;

  emcy)
    grep -Eq '^fault node 4 emcy code 0x2310 register 0x03' drive-master.out ||
      fail "EMCY not decoded to node 4 / code 0x2310 / register 0x03: $(grep '^fault' drive-master.out)"
    frames > frames.txt
    grep -Eq ' 084 102303' frames.txt || fail "no EMCY frame 084#102303... in candump.log"
    [ -z "$(awk '$2 ~ /^08[12356]$/' frames.txt)" ] || fail "EMCY from a healthy node"
    ok "EMCY 084#102303.. on the wire, decoded to node 4, code 0x2310, error register 0x03"
    check_states drive-master.out fault 4
    check_states drive-master.out quick-stop-active 1 2 3 5 6
    ;;

  flood)
    for r in quiet1 busrate quiet2 cpurate; do
      grep -q '^drive-master: ok' "dm-$r.out" || fail "dm-$r.out: the run did not finish ok"
      check_final_positions "dm-$r.out"
      [ "$(field heartbeat_losses "dm-$r.out")" = 0 ] || fail "$r: heartbeat loss"
    done
    for r in busrate:1 cpurate:10; do
      factor=${r#*:}
      r=${r%:*}
      # vcan0's count includes the master's and the drives' own frames (about twice the master's).
      sent=$(field vcan0_frames "dm-$r.out")
      own=$(field sent "dm-$r.out")
      [ "$sent" -gt $(((2 + factor) * own)) ] ||
        fail "$r: the flood was weak: $sent frames on vcan0, $own of them the master's"
      # The kernel's CAN_RAW_FILTER kept the flood out of the master's socket entirely.
      [ "$(field rx_ignored "dm-$r.out")" = 0 ] || fail "$r: flood frames reached the master's socket"
      [ "$(field rx_dropped "dm-$r.out")" = 0 ] || fail "$r: the master's receive queue overflowed"
      ok "$r flood: $sent frames on vcan0 during the run, none reached the master (rx_ignored 0, rx_dropped 0)"
    done
    # Deadlines. Under qemu TCG on a shared host the whole guest stalls now and then, on a
    # quiet bus too (1-15 % of cycles more than a cycle late, and a median of 0.4-3 ms, varying
    # from run to run with the host's load), so absolute counts do not say what the flood did.
    # The median does: a flood that made the master late would move the typical cycle, stalls
    # do not. Pass when the median wake-up lateness under each flood is within one cycle of the
    # worse quiet run's; the tails are reported.
    q=$(awk '/^lateness:/ {print $3}' dm-quiet1.out dm-quiet2.out | sort -g | tail -1)
    for r in busrate cpurate; do
      m=$(awk '/^lateness:/ {print $3}' "dm-$r.out")
      awk -v m="$m" -v q="$q" 'BEGIN { exit !(m <= q + 4000) }' ||
        fail "$r flood: median wake-up lateness $m us (quiet runs: up to $q us; one cycle 4000 us)"
      ok "$r flood: median lateness $m us (quiet up to $q us); $(grep '^lateness:' "dm-$r.out" | cut -d' ' -f2-); $(field late_over_one_cycle "dm-$r.out") of $(field cycles "dm-$r.out") cycles more than one cycle late (quiet: $(field late_over_one_cycle dm-quiet1.out), $(field late_over_one_cycle dm-quiet2.out)); worst cycle work $(field work_max_us "dm-$r.out") us"
    done
    ;;
  *) fail "unknown scenario" ;;
esac
