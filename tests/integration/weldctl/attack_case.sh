#!/usr/bin/env bash
# The intake under attack, on the host: weldctl --sim with an authenticated intake on loopback
# takes a weld streamed by `weldpath send --key` twice, once alone and once while intake_attack
# keeps 200 connections busy (garbage, trickled bytes, silence). Both welds must complete; the
# cycle's overruns of both runs are printed side by side (measured in this run, not asserted:
# timing is the machine's). Also: weldctl refuses a non-loopback intake without a key, and a key
# file that others can read.
# usage: attack_case.sh WELDCTL WELDPATH INTAKE_ATTACK CONFIG OUTDIR
set -u
weldctl=$1 wp=$2 attack=$3 config=$4 out=$5
rm -rf "$out" && mkdir -p "$out"
fails=0
check() {  # check DESCRIPTION COMMAND...
  if eval "$2"; then echo "ok: $1"; else echo "FAILED: $1"; fails=$((fails + 1)); fi
}

key="$out/intake.key"
(umask 077 && head -c 32 /dev/urandom | od -An -tx1 -v | tr -d ' \n' >"$key" && echo >>"$key")
port=$((20000 + $$ % 20000))
# The target's configuration (the mean-joint weld), on loopback, simulated drives, the part frame
# at the base frame (the weld below is given in base coordinates).
sed -e 's|^interface = .*|interface = "sim"|' -e "s|^port = .*|port = $port|" \
    -e 's|^address = .*|address = "127.0.0.1"|' -e "s|^key_file = .*|key_file = \"$key\"|" \
    -e 's|^cpu = .*|cpu = -1|' -e 's|^xyz = .*|xyz = [0, 0, 0]|' -e 's|^yaw = .*|yaw = 0|' \
    "$config" >"$out/weldctl.toml"
# The weld: the first 8 s of the target's 56 s pipe-bride turn (as weldctl.target.weld runs it),
# its last second slowed to rest (t = 7 + 2 (1 - sqrt(8 - s)) for s > 7), 9 s in all.
tb=1.074223,-0.697492,2.736508,-0.065876,1.264820,-0.883912
home=1.5707963267948966,-1.0471975511965976,3.141592653589793,0,1.0471975511965976,0
"$wp" simulate --path pipe-bride --strategy mean --mean-iterations 0 --theta-bar "$tb" --k-null 5 \
  --period 56 --ramp-s 1 --placement 0.356592,0.0620453,0.151352,0.282006 --seed "$home" \
  --no-plots --quiet --out "$out/offline" || exit 1
awk -F, -v T=8 'NR == 1 { print "t,px,py,pz,qx,qy,qz"; next }
  $1 <= T { s = $1; t = s < T - 1 ? s : T - 1 + 2 * (1 - sqrt(T - s))
            printf "%.6f,%s,%s,%s,%s,%s,%s\n", t, $9, $10, $11, $12, $13, $14 }' \
  "$out/offline/trajectory.csv" >"$out/weld.csv"

# The refusals at start-up.
sed -e 's|^address = .*|address = "0.0.0.0"|' -e '/^key_file = /d' "$out/weldctl.toml" >"$out/open.toml"
"$weldctl" --config "$out/open.toml" --check-config >"$out/open.log" 2>&1
rc=$?
check "a non-loopback intake without a key is refused (exit 2)" "[ $rc -eq 2 ]"
check "... saying why" "grep -q 'not a loopback address.*key_file' '$out/open.log'"
cp "$key" "$out/readable.key" && chmod 644 "$out/readable.key"
sed -e "s|^key_file = .*|key_file = \"$out/readable.key\"|" "$out/weldctl.toml" >"$out/readable.toml"
"$weldctl" --config "$out/readable.toml" --check-config >"$out/readable.log" 2>&1
rc=$?
check "a key file others can read is refused (exit 2)" "[ $rc -eq 2 ] && grep -q 'chmod 600' '$out/readable.log'"
sed -e 's|^address = .*|address = "0.0.0.0"|' "$out/weldctl.toml" >"$out/keyed.toml"
check "a non-loopback intake with a key is accepted" \
  "'$weldctl' --config '$out/keyed.toml' --check-config >'$out/keyed.log' 2>&1"

# weld NAME [attack]: one weld streamed to a fresh weldctl; prints its overruns line.
weld() {
  local name=$1 with_attack=${2:-} apid=""
  "$weldctl" --config "$out/weldctl.toml" --exit-after-run >"$out/$name.weldctl.log" 2>&1 &
  local wpid=$!
  local up=1
  for _ in $(seq 100); do
    "$wp" status --key "$key" --to "127.0.0.1:$port" >/dev/null 2>&1 && { up=0; break; }
    sleep 0.1
  done
  local rc=1 spid
  if [ $up -eq 0 ]; then
    "$wp" send --key "$key" --to "127.0.0.1:$port" "$out/weld.csv" --quiet >"$out/$name.send.log" 2>&1 &
    spid=$!
    if [ -n "$with_attack" ]; then
      # The attack starts once the weld is under way (the controller left idle: its log says so).
      for _ in $(seq 300); do grep -q 'idle -> ' "$out/$name.weldctl.log" && break; sleep 0.05; done
      "$attack" "$port" 200 >"$out/$name.attack.log" 2>&1 &
      apid=$!
    fi
    wait "$spid"
    rc=$?
  fi
  if [ -n "$apid" ]; then kill -TERM "$apid"; wait "$apid"; fi
  # weldctl leaves after the run; one that did not get a run is stopped.
  for _ in $(seq 100); do kill -0 "$wpid" 2>/dev/null || break; sleep 0.1; done
  kill -TERM "$wpid" 2>/dev/null
  wait "$wpid"
  check "$name: the weld completes" "[ $rc -eq 0 ] && grep -q 'run complete' '$out/$name.send.log'"
}

weld alone
weld attacked attack
check "attacked: the attack's connections were refused and logged" \
  "[ \$(grep -c 'connection dropped' '$out/attacked.weldctl.log') -gt 0 ]"
overruns() { sed -n 's/.*cycles \([0-9]*\), overruns \([0-9]*\).*/\1 cycles, \2 overruns/p' "$1" | tail -n 1; }
echo "the intake under attack (200 connections: garbage, trickled bytes, silence):"
echo "  weld alone:    $(overruns "$out/alone.send.log")"
echo "  weld attacked: $(overruns "$out/attacked.send.log")"
echo "  $(cat "$out/attacked.attack.log" 2>/dev/null)"
echo "  refusals logged by weldctl: $(grep -c 'connection dropped' "$out/attacked.weldctl.log")"
grep 'connection dropped' "$out/attacked.weldctl.log" | sed 's/^.*client [0-9.:]*: //' |
  sed 's/[0-9][0-9]* bytes/N bytes/' | sort | uniq -c | sort -rn | head -n 5 | sed 's/^/   /'
[ $fails -eq 0 ] && echo "attack case passed" || echo "attack case: $fails check(s) failed"
[ $fails -eq 0 ]
