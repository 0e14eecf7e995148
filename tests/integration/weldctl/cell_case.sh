#!/usr/bin/env bash
# A non-Puma cell end to end on the Linux target: the UR5e cell (firmware/cells/ur5e-torch.toml,
# from a URDF, resolved on the host as the target reads it) drives the emulated drives and
# weldctl alike. In one boot: weldctl's self-test passes on it; then a pipe-bride weld streamed
# from the host runs to the end, its executed commands equal the offline prediction on the same
# cell, and the drives end within one encoder count.
# usage: cell_case.sh SOURCE_ROOT BUILD_DIR
set -uo pipefail
# The host computes with the libm variants the target gets (bit-for-bit predictions).
# shellcheck source=tools/target/target-libm.sh
source "$(dirname "$0")/../../../tools/target/target-libm.sh"
root=$1 build=$2
wp="$build/tools/weldpath/weldpath"
# The image's intake key (made by target-image): the guest's weldctl listens on 0.0.0.0 with it.
key="$root/build/target/intake.key"
out="$build/target-artifacts/weldctl.cell"
rm -rf "$out" && mkdir -p "$out/share" "$out/files"
fail=0
check() { if eval "$2"; then echo "ok: $1"; else echo "FAIL: $1"; fail=1; fi; }

# The part in front of the UR5e's base, turned a quarter turn (where the arm is well conditioned
# all the way round: docs/cells.md), mid-joint strategy, 20 s per turn.
placement=0.05,0,0.19,1.5708
"$wp" cell resolve --cell "$root/firmware/cells/ur5e-torch.toml" --out "$out/files/cell.toml" || exit 1
# The example weldctl.toml on this cell, supervised at its drives' ratings; heartbeat 50/300 ms
# and a 0.1 rad following-error bound for the stalls of a TCG guest.
sed -e 's|^# file = .*|file = "/files/cell.toml"|' -e '/^max_velocity = /d' -e '/^max_acceleration = /d' \
    -e '/^theta = /d' -e 's|^address = .*|address = "0.0.0.0"|' -e 's|^# key_file = .*|key_file = "/etc/arcsym/intake.key"|' \
    -e 's|^xyz = .*|xyz = [0.05, 0.0, 0.19]|' -e 's|^yaw = .*|yaw = 1.5708|' \
    -e 's|^heartbeat_ms = .*|heartbeat_ms = 50|' -e 's|^heartbeat_timeout_ms = .*|heartbeat_timeout_ms = 300|' \
    -e 's|^max_following_error_rad = .*|max_following_error_rad = 0.1|' \
    "$root/firmware/config/weldctl.toml" >"$out/files/weldctl.toml"
cp "$root/tests/integration/weldctl/cell_guest.sh" "$out/files/cell_guest.sh"
"$wp" simulate --cell "$out/files/cell.toml" --path pipe-bride --strategy mid --period 20 --ramp-s 1 \
  --placement "$placement" --seed-from-drives --no-plots --quiet --out "$out/offline" || { echo "FAIL: the offline prediction"; exit 1; }

# shellcheck source=tools/target/loopback.sh
source "$root/tools/target/loopback.sh"
port=$(loopback_free_port) || exit 1
"$root/tools/arcsym" target-run --timeout 300 --cpus 2 --share "$out/share" \
  --file "$out/files/weldctl.toml" --file "$out/files/cell.toml" --file "$out/files/cell_guest.sh" \
  --fwd "$port:5555" -- sh /files/cell_guest.sh >"$out/target.log" 2>&1 &
target=$!
# weldctl answers STATUS once the self-test is over and the weld's weldctl listens.
up=1
for _ in $(seq 1 400); do
  "$wp" status --key "$key" --to "127.0.0.1:$port" >/dev/null 2>&1 && { up=0; break; }
  kill -0 $target 2>/dev/null || break
  sleep 0.5
done
send_rc=1
[ $up -eq 0 ] && { "$wp" send --key "$key" --to "127.0.0.1:$port" --path pipe-bride --period 20 --ramp-s 1 --quiet >"$out/send.log" 2>&1; send_rc=$?; }
wait $target
cat "$out/send.log" 2>/dev/null
grep -E '^(weldctl: (cell|self-test)|puma-drives: cell|self-test-exit|weldctl-exit)' "$out/target.log"
check "the emulated drives read the UR5e cell" "[ \$(grep -c '^puma-drives: cell ur5e-torch' '$out/target.log') -eq 2 ]"
check "weldctl reads the same cell" "grep -q '^weldctl: cell ur5e-torch (/files/cell.toml)' '$out/target.log'"
check "the self-test passes on it (exit 0)" \
  "grep -q '^weldctl: self-test passed: ' '$out/target.log' && grep -q '^self-test-exit=0' '$out/target.log'"
check "weldpath send reports the path complete" "[ $send_rc -eq 0 ] && grep -q 'path complete' '$out/send.log'"
"$wp" compare --cell "$out/files/cell.toml" --predicted "$out/offline/trajectory.csv" \
  --executed "$out/share/executed.csv" --out "$out/compare" --no-plots >"$out/compare.log" 2>&1
cat "$out/compare.log"
check "every sample executed" "grep -q '\"path_complete\": true' '$out/compare/compare.json'"
# Bit for bit: seeded as weldctl reads the drives, the libm variants the target's (1.6e-14 rad
# before the seed, 0 with both).
check "executed commands equal the offline prediction on the same cell bit for bit" \
  "python3 -c 'import json, sys; sys.exit(0 if json.load(open(sys.argv[1]))[\"max_command_difference_rad\"] == 0.0 else 1)' '$out/compare/compare.json'"
check "drives end within one encoder count" \
  "awk -F': ' '/final_max_counts/ { exit !(\$2 + 0 <= 1.0) }' '$out/compare/compare.json'"
check "weldctl ended idle (exit 0)" "grep -q '^weldctl-exit=0' '$out/target.log'"
[ $fail -eq 0 ] || { echo "--- target console ---"; tail -40 "$out/target.log"; }
exit $fail
