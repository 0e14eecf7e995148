#!/usr/bin/env bash
# One end-to-end case of weldctl on the Linux target, driven from the host by weldpath:
#   weld    the demo's weld: four turns of the pipe-bride at the default 4 ms cycle; the
#           executed commands equal the offline prediction (same core code on both sides), turns
#           2 and 3 end where the turn before ended (the weld repeats; turn 4 ends with the stop
#           ramp), the drives end within one encoder count, no heap allocation during the run
#   reject  a path with a jump is refused before anything moves; weldctl stays idle and the
#           drives never leave their start
#   kill    drive 3 stops answering mid-path: weldpath reports the fault and exits non-zero,
#           weldctl quick-stops the others and ends in fault; its record and log run up to the
#           fault and end with it
#   csv     an exported path: the 5 mm/s quarter-saddle CSV (docs/examples/welds) passes check
#           with weldctl's configuration, is streamed and runs to the end; executed = predicted
#   program the two-seam weld program (docs/examples/welds/two-seams.toml) with the emulated
#           power source on the bus (node 10): check passes, the planned samples are streamed
#           and run to the end; the arc is struck, established and burnt back once per seam,
#           the torch waiting for it; executed = predicted
#   noarc   the same program, the power source never striking an arc: the run stops at the
#           first seam's start under "arc not established", reported to weldpath send, the
#           torch never having left the seam's start, the gas closed after its post-flow
# usage: run_case.sh SOURCE_ROOT BUILD_DIR CASE
set -uo pipefail
# The host computes with the libm variants the target gets (bit-for-bit predictions).
# shellcheck source=tools/target/target-libm.sh
source "$(dirname "$0")/../../../tools/target/target-libm.sh"
root=$1 build=$2 case=$3
wp="$build/tools/weldpath/weldpath"
# The image's intake key (made by target-image): the guest's weldctl listens on 0.0.0.0 with it.
key="$root/build/target/intake.key"
out="$build/target-artifacts/weldctl.$case"
rm -rf "$out" && mkdir -p "$out/share" "$out/files"
fail=0
check() { if eval "$2"; then echo "ok: $1"; else echo "FAIL: $1"; fail=1; fi; }
# json_true FILE EXPR: the Python expression EXPR over the JSON object j holds; a missing key
# or an unreadable file is a failure, not a pass.
json_true() {
  python3 -c 'import json, sys; j = json.load(open(sys.argv[1])); sys.exit(0 if eval(sys.argv[2]) else 1)' "$1" "$2"
}

# The demo's run (tools/arcsym.d/demo.sh): mean-joint strategy at the optimised placement, four
# turns of 14 s (the paper's 280 s time-scaled by 20, and k_null scaled by the same 20).
period=14 turns=4 k_null=20
home=1.5707963267948966,-1.0471975511965976,3.141592653589793,0,1.0471975511965976,0
tb=1.074223,-0.697492,2.736508,-0.065876,1.264820,-0.883912
placement=0.356592,0.0620453,0.151352,0.282006
sed -e 's|^strategy = .*|strategy = "mean"|' -e "s|^# theta_bar = .*|theta_bar = [${tb//,/, }]|" \
    -e "s|^k_null = .*|k_null = $k_null|" -e 's|^address = .*|address = "0.0.0.0"|' -e 's|^# key_file = .*|key_file = "/etc/arcsym/intake.key"|' \
    -e 's|^xyz = .*|xyz = [0.356592, 0.0620453, 0.151352]|' -e 's|^yaw = .*|yaw = 0.282006|' \
    -e "s|^theta = .*|theta = [${home//,/, }]|" \
    -e 's|^heartbeat_ms = .*|heartbeat_ms = 50|' -e 's|^heartbeat_timeout_ms = .*|heartbeat_timeout_ms = 300|' \
    -e 's|^max_following_error_rad = .*|max_following_error_rad = 0.1|' \
    "$root/firmware/config/weldctl.toml" >"$out/files/weldctl.toml"
# (Heartbeat 50/300 ms and a 0.1 rad following-error bound: the TCG guest stalls for up to
# ~100 ms on a loaded host, which the hardware defaults 20/60 ms and 0.02 rad would call a fault.)
# Exported paths and programs: weldctl's own defaults (mid strategy, the part at the base frame),
# with allowances for the TCG guest; these runs are longer (25-44 s), and a 300 ms heartbeat
# consumer lost node 1 after 27 s of the program on a host at load 15 (a guest stall, not the
# fault under test), so 1 s here as in the fault campaign.
case $case in
  csv|program|noarc)
    sed -e 's|^address = .*|address = "0.0.0.0"|' -e 's|^# key_file = .*|key_file = "/etc/arcsym/intake.key"|' \
        -e 's|^heartbeat_ms = .*|heartbeat_ms = 50|' -e 's|^heartbeat_timeout_ms = .*|heartbeat_timeout_ms = 1000|' \
        -e 's|^max_following_error_rad = .*|max_following_error_rad = 0.1|' \
        "$root/firmware/config/weldctl.toml" >"$out/files/weldctl.toml" ;;
esac
case $case in
  program|noarc)
    printf '\n[power_source]\nnode = 10\npreflow_s = 0.3\nignition_timeout_s = 1.0\nburnback_s = 0.08\npostflow_s = 0.5\n' \
      >>"$out/files/weldctl.toml" ;;
esac
echo "$home" >"$out/files/home.txt"
: >"$out/files/drive-args.txt"
cp "$root/tests/integration/weldctl/guest.sh" "$out/files/guest.sh"
case $case in
  kill) echo "--at '12:silence 3'" >"$out/files/drive-args.txt" ;;
  program)
    echo "--power-source 10" >"$out/files/drive-args.txt"
    # The power source's frames (NMT, EMCY, TPDO1, RPDO1, SDO, heartbeat of node 10) for tshark.
    echo "000:7FF,08A:7FF,18A:7FF,20A:7FF,58A:7FF,60A:7FF,70A:7FF" >"$out/files/candump-filter" ;;
  noarc) echo "--power-source 10 --at '0:arc no-ignite'" >"$out/files/drive-args.txt" ;;
esac

# shellcheck source=tools/target/loopback.sh
source "$root/tools/target/loopback.sh"
port=$(loopback_free_port) || exit 1
"$root/tools/arcsym" target-run --timeout 300 --cpus 2 --share "$out/share" \
  --file "$out/files/weldctl.toml" --file "$out/files/home.txt" --file "$out/files/guest.sh" \
  --file "$out/files/drive-args.txt" $([ -f "$out/files/candump-filter" ] && echo "--file $out/files/candump-filter") \
  --fwd "$port:5555" -- sh /files/guest.sh >"$out/target.log" 2>&1 &
target=$!
for _ in $(seq 1 240); do
  "$wp" status --key "$key" --to "127.0.0.1:$port" >/dev/null 2>&1 && break
  kill -0 $target 2>/dev/null || break
  sleep 0.5
done

case $case in
  weld)
    "$wp" simulate --path pipe-bride --strategy mean --mean-iterations 0 --theta-bar "$tb" --k-null $k_null \
      --period $period --turns $turns --ramp-s 1 --placement "$placement" --seed "$home" --seed-from-drives \
      --no-plots --quiet --out "$out/offline"
    "$wp" send --key "$key" --to "127.0.0.1:$port" --path pipe-bride --period $period --turns $turns --ramp-s 1 \
      --quiet >"$out/send.log" 2>&1
    send_rc=$?
    wait $target
    cat "$out/send.log"
    check "weldpath send reports the path complete" "[ $send_rc -eq 0 ] && grep -q 'path complete' '$out/send.log'"
    "$wp" compare --predicted "$out/offline/trajectory.csv" --executed "$out/share/executed.csv" \
      --out "$out/compare" --no-plots >"$out/compare.log" 2>&1
    cat "$out/compare.log"
    cj="$out/compare/compare.json"
    # Every path sample after the first is compared (compare skips index 0): the prediction's
    # rows less its header and that one.
    want=$(($(wc -l <"$out/offline/trajectory.csv") - 2))
    check "every sample executed" "json_true '$cj' 'j[\"path_complete\"] is True'"
    check "every sample compared ($want)" "json_true '$cj' 'j[\"samples_compared\"] == $want'"
    # Bit for bit: the same code, the same seed (the drives' counts), the same libm variants on
    # host and target (tools/target/target-libm.sh; 7.1e-15 rad without).
    check "executed commands equal the offline prediction bit for bit" \
      "json_true '$cj' 'j[\"max_command_difference_rad\"] == 0.0'"
    # The paper's point, as the demo's summary says it: from turn 2 on each full-speed turn of the
    # executed weld ends where the one before ended (per_turn from the prediction's turn
    # boundaries; the last turn ends with the stop ramp and is not judged).
    check "executed: $turns turns, turns 2-$((turns - 1)) end where the turn before ended (< 1e-6 rad)" \
      "awk -F': ' '/\"cyclic_error_rad\"/ { n++; if (n > 1 && n < $turns && !(\$2 + 0 < 1e-6)) bad = 1 } END { exit !(n == $turns && !bad) }' '$out/compare/compare.json'"
    check "the report says so in words" "grep -q '^executed: turn 3 ends where turn 2 ended, to ' '$out/compare.log'"
    check "drives end within one encoder count" "json_true '$cj' 'j[\"final_max_counts\"] <= 1.0'"
    check "no trace record dropped" "grep -q 'weldctl-exit=' '$out/target.log' && ! grep -q 'trace records dropped' '$out/target.log'"
    check "no heap allocation during the run" "grep -q 'heap allocations during the run: 0' '$out/target.log'"
    check "weldctl ended idle (exit 0)" "grep -q 'weldctl-exit=0' '$out/target.log'"
    ;;
  reject)
    # The pipe-bride as a CSV path (part frame), with a 20 cm jump halfway. weldpath's C2 spline
    # turns the step into a steep curve that rings on the intervals before it, so weldctl's
    # validator refuses it at the first limit the samples break (an acceleration before the
    # 4 cm-per-cycle jump itself); the jump verdict alone is a unit test (PathValidator).
    awk 'BEGIN {
      pi = 3.141592653589793; w = 2 * pi / 2800; b = -0.75 * pi  # slow: starts from rest within the limits
      print "t,px,py,pz,qx,qy,qz"
      for (i = 0; i <= 200; i++) {
        t = i * 0.02; a = pi / 2 + w * t
        jump = (i >= 100) ? 0.2 : 0
        printf "%.3f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f\n", t, 0.1 * cos(w * t) + jump, 0.6 + 0.1 * sin(w * t), -0.59, sin(a) * sin(b), -cos(a) * sin(b), cos(b)
      }
    }' >"$out/jump.csv"
    "$wp" send --key "$key" --to "127.0.0.1:$port" "$out/jump.csv" --quiet >"$out/send.log" 2>&1
    send_rc=$?
    "$wp" status --key "$key" --to "127.0.0.1:$port" >"$out/status.log" 2>&1
    touch "$out/share/host-done"  # weldctl has nothing to run: the guest stops it now
    wait $target
    cat "$out/send.log"
    check "weldpath send exits non-zero on the rejection" "[ $send_rc -ne 0 ]"
    check "weldctl's validator refuses it, naming the sample and the limit" \
      "grep -Eq 'path rejected: sample [0-9]+: (joint [0-9] (acceleration|velocity)|.*jump)' '$out/send.log'"
    check "weldctl stays idle" "grep -qi 'idle' '$out/status.log'"
    check "nothing moved: no run was recorded" "[ ! -s '$out/share/executed.csv' ] || [ \$(wc -l <'$out/share/executed.csv') -le 1 ]"
    check "weldctl stopped by SIGTERM exits 0" "grep -q 'weldctl-exit=0' '$out/target.log'"
    ;;
  csv|program)
    file="$root/docs/examples/welds/quarter-saddle.csv"
    [ "$case" = program ] && file="$root/docs/examples/welds/two-seams.toml"
    "$wp" check "$file" --config "$out/files/weldctl.toml" >"$out/check.log" 2>&1
    check_rc=$?
    "$wp" simulate --path "$file" --strategy mid --seed "$home" --seed-from-drives --no-plots --quiet --out "$out/offline"
    "$wp" send --key "$key" --to "127.0.0.1:$port" "$file" --quiet >"$out/send.log" 2>&1
    send_rc=$?
    wait $target
    cat "$out/check.log" "$out/send.log"
    check "weldpath check accepts it with weldctl's configuration" "[ $check_rc -eq 0 ]"
    check "weldpath send reports the path complete" "[ $send_rc -eq 0 ] && grep -q 'path complete' '$out/send.log'"
    "$wp" compare --predicted "$out/offline/trajectory.csv" --executed "$out/share/executed.csv" \
      --out "$out/compare" --no-plots >"$out/compare.log" 2>&1
    cat "$out/compare.log"
    check "every sample executed" "grep -q '\"path_complete\": true' '$out/compare/compare.json'"
    # simulate starts the samples as weldctl's validator does (the first frame's roll from the
    # joints the run starts from), is seeded as weldctl reads its drives, and plans and predicts
    # with the libm variants the target computes with (tools/target/target-libm.sh; without
    # that 4.4e-15 rad on the quarter-saddle, 8.9e-15 on the program). From x = (1,0,0) and
    # the exact home it was 4.1e-6 and 7.0e-6.
    check "executed commands equal the offline prediction bit for bit" \
      "json_true '$out/compare/compare.json' 'j[\"max_command_difference_rad\"] == 0.0'"
    check "weldctl ended idle (exit 0)" "grep -q 'weldctl-exit=0' '$out/target.log'"
    if [ "$case" = program ]; then
      # The arc's timeline as weldctl logged it, for the summary.
      grep -o 'arc: .*' "$out/target.log" >"$out/arc-timeline.txt"
      echo "--- arc timeline ---"; grep 'weldctl: \[.*arc: ' "$out/target.log"
      check "the arc was struck and established once per seam" \
        "[ \$(grep -c 'arc: striking -> welding' '$out/arc-timeline.txt') -eq 2 ]"
      check "each arc ended with its burn-back, then the post-flow, then the gas off" \
        "[ \$(grep -c 'arc: welding -> burn-back' '$out/arc-timeline.txt') -eq 2 ] && [ \$(grep -c 'arc: burn-back -> post-flow' '$out/arc-timeline.txt') -eq 2 ] && [ \$(grep -c 'arc: post-flow -> off' '$out/arc-timeline.txt') -eq 2 ]"
      check "weldpath send reports both arcs and the wait for them" \
        "grep -Eq 'arc: 2 established; the torch waited [1-9][0-9]* cycles' '$out/send.log'"
      # The same arcs on the wire, as Wireshark's CANopen dissector reads the power source's
      # frames, independent of arcsym's codec: every frame CANopen and well formed; its device
      # type read at bring-up (profile 401); the outputs weldctl sent (RPDO1: bits, wire feed
      # LE in 0.01 m/min), changes only, must run off, gas, gas+arc+wire feed (8.00 m/min,
      # weldctl's default, on the first seam; 6.50, its own, on the second), gas+arc with the wire
      # stopped (burn-back), gas, off, once per seam; and the source reported the arc established:
      # 190 A and 160 A (TPDO1 03 BE00, 03 A000: 30 A + 20 A per m/min). (No grep -q after
      # tshark: under pipefail its early exit would fail tshark with SIGPIPE.)
      ts() { tshark -r "$out/share/candump.log" -d can.subdissector,canopen "$@" 2>/dev/null; }
      check "tshark reads every logged frame of the power source as well-formed CANopen" \
        "[ -s '$out/share/candump.log' ] && ! grep -q DROPCOUNT '$out/share/candump.log' && [ \$(ts -Y canopen -T fields -e frame.number | wc -l) -eq \$(wc -l <'$out/share/candump.log') ] && [ -z \"\$(ts -Y '_ws.malformed || _ws.expert' | head -1)\" ]"
      check "bring-up read its device type 0x000F0191 (CiA 401)" \
        "ts -Y 'canopen.function_code == 11 && canopen.sdo.main_idx == 0x1000' -T fields -e canopen.sdo.data.bytes | grep -i '^91010f00' >/dev/null"
      ts -Y 'canopen.function_code == 4 && canopen.node_id == 10' -T fields -e canopen.pdo.data.bytes |
        awk '("" $0) != ("" last) { print; last = $0 }' >"$out/power-source-outputs.txt"
      check "the outputs on the wire: off, gas, arc + wire feed, burn-back, gas, off, per seam" \
        "[ \"\$(tr '\n' ' ' <'$out/power-source-outputs.txt')\" = '000000 010000 032003 030000 010000 000000 010000 038a02 030000 010000 000000 ' ]"
      ts -Y 'canopen.function_code == 3 && canopen.node_id == 10' -T fields -e canopen.pdo.data.bytes |
        awk '("" $0) != ("" last) { print; last = $0 }' >"$out/power-source-inputs.txt"
      check "the power source reported the arc established, at 190 A on the first seam and 160 A on the second" \
        "grep -x '03be00' '$out/power-source-inputs.txt' >/dev/null && grep -x '03a000' '$out/power-source-inputs.txt' >/dev/null"
    fi
    ;;
  noarc)
    file="$root/docs/examples/welds/two-seams.toml"
    "$wp" send --key "$key" --to "127.0.0.1:$port" "$file" --quiet >"$out/send.log" 2>&1
    send_rc=$?
    wait $target
    cat "$out/send.log"
    grep 'weldctl: \[.*arc: ' "$out/target.log"
    check "weldpath send exits non-zero" "[ $send_rc -ne 0 ]"
    check "weldpath reports the reason" "grep -q 'run ENDED: arc not established' '$out/send.log'"
    check "weldctl logged the stop reason" "grep -q 'stop: arc not established' '$out/target.log'"
    check "the arc was struck, never established, the gas closed after the post-flow" \
      "grep -q 'arc: pre-flow -> striking' '$out/target.log' && ! grep -q 'arc: striking -> welding' '$out/target.log' && grep -q 'arc: post-flow -> off' '$out/target.log'"
    check "the torch never travelled along the seam (no arc, no weld)" \
      "grep -q 'arc: 0 established' '$out/send.log'"
    check "weldctl ended idle (exit 0)" "grep -q 'weldctl-exit=0' '$out/target.log'"
    ;;
  kill)
    "$wp" send --key "$key" --to "127.0.0.1:$port" --path pipe-bride --period $period --turns $turns --ramp-s 1 \
      --quiet >"$out/send.log" 2>&1
    send_rc=$?
    wait $target
    cat "$out/send.log"
    check "weldpath send exits non-zero" "[ $send_rc -ne 0 ]"
    check "weldpath reports the lost drive" "grep -qiE 'heartbeat|node 3' '$out/send.log'"
    check "weldctl logged the stop reason" "grep -q 'stop: heartbeat lost' '$out/target.log'"
    check "weldctl ended in fault (exit 5)" "grep -q 'weldctl-exit=5' '$out/target.log'"
    # Nothing lost: the record runs up to the fault and ends holding in it, every row whole; the
    # last stop the log reports is the fault's.
    check "every record row is whole (16 fields)" "awk -F, 'NF != 16 { bad = 1 } END { exit bad }' '$out/share/executed.csv'"
    check "the record has the path and ends in fault" \
      "grep -q ',running$' '$out/share/executed.csv' && tail -1 '$out/share/executed.csv' | grep -q ',fault$'"
    check "the last stop the log reports is the heartbeat loss" \
      "grep 'stop: ' '$out/target.log' | tail -1 | grep -q 'stop: heartbeat lost'"
    ;;
esac
[ $fail -eq 0 ] || { echo "--- target console ---"; tail -30 "$out/target.log"; }
exit $fail
