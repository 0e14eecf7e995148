#!/usr/bin/env bash
# Nothing lost: weldctl on simulated drives (--sim) follows a pipe-bride streamed by weldpath
# send, recording (--record), and the run is cut:
#   sigterm    weldctl gets SIGTERM mid-path: it stops the run first (reason "shutdown", the
#              controlled ramp), then exits 0
#   host_gone  the host (weldpath send) is killed mid-stream: the intake stops the run (reason
#              "host lost", before the ring runs dry) and, with --exit-after-run, weldctl exits 0
# Either way the record is complete up to the stop (every row whole, the last rows the ramp
# down, the very last at rest in idle) and the log ends with the stop and its reason.
# usage: nothing_lost_case.sh SOURCE_ROOT WELDCTL WELDPATH OUTDIR CASE
set -uo pipefail
root=$1 weldctl=$2 wp=$3 out=$4 case=$5
rm -rf "$out" && mkdir -p "$out"
fail=0
check() { if eval "$2"; then echo "ok: $1"; else echo "FAIL: $1"; fail=1; fi; }

# shellcheck source=tools/target/loopback.sh
source "$root/tools/target/loopback.sh"
port=$(loopback_free_port) || exit 1
sed -e "s|^port = .*|port = $port|" "$root/firmware/config/weldctl.toml" >"$out/weldctl.toml"
extra=()
[ "$case" = host_gone ] && extra=(--exit-after-run)
"$weldctl" --config "$out/weldctl.toml" --sim --record "$out/record.csv" "${extra[@]}" \
  >"$out/stdout.log" 2>"$out/stderr.log" &
wpid=$!
for _ in $(seq 1 600); do
  "$wp" status --to "127.0.0.1:$port" >/dev/null 2>&1 && break
  kill -0 $wpid 2>/dev/null || break
  sleep 0.05
done
if [ "$case" = host_gone ]; then
  # A path the host streams itself (a CSV file, 60 s: longer than the ring holds, so the host is
  # still sending when it goes): a slow arc of the pipe-bride circle in the part frame, from rest.
  awk 'BEGIN {
    pi = 3.141592653589793; w = 2 * pi / 2800; b = -0.75 * pi
    print "t,px,py,pz,qx,qy,qz"
    for (i = 0; i <= 3000; i++) {
      t = i * 0.02; a = pi / 2 + w * t
      printf "%.3f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f\n", t, 0.1 * cos(w * t), 0.6 + 0.1 * sin(w * t), -0.59, sin(a) * sin(b), -cos(a) * sin(b), cos(b)
    }
  }' >"$out/arc.csv"
  "$wp" send --to "127.0.0.1:$port" "$out/arc.csv" --quiet >"$out/send.log" 2>&1 &
else
  "$wp" send --to "127.0.0.1:$port" --path pipe-bride --period 56 --ramp-s 1 --quiet >"$out/send.log" 2>&1 &
fi
spid=$!
# The event the cut waits for: 300 recorded cycles of the path itself (the logger writes the
# record every 10 ms), or weldctl gone; bounded.
for _ in $(seq 1 2400); do
  [ "$(awk -F, '$15 > 0 && $16 == "running"' "$out/record.csv" 2>/dev/null | wc -l)" -ge 300 ] && break
  kill -0 $wpid 2>/dev/null || break
  sleep 0.05
done
case $case in
  sigterm) kill -TERM $wpid ;;
  host_gone) kill -KILL $spid ;;
  *) echo "unknown case $case"; exit 2 ;;
esac
wait $wpid
rc=$?
kill $spid 2>/dev/null
wait $spid 2>/dev/null
cat "$out/stderr.log"

reason="shutdown"
[ "$case" = host_gone ] && reason="host lost"
check "weldctl exits 0 (got $rc)" "[ $rc -eq 0 ]"
check "the path ran before the cut" "[ \$(awk -F, '\$16 == \"running\"' '$out/record.csv' | wc -l) -ge 300 ]"
check "every record row is whole (16 fields)" "awk -F, 'NF != 16 { bad = 1 } END { exit bad }' '$out/record.csv'"
# The stop's cycle, from the log's time stamp, is in the record; after it only the ramp down
# (stopping) and rest (idle).
stop_t=$(grep 'stop: ' "$out/stderr.log" | tail -1 | sed -n 's/^weldctl: \[ *\([0-9.]*\) s\].*/\1/p')
check "the record holds the stop's cycle ($stop_t s), then only the ramp down and rest" \
  "awk -F, -v t='$stop_t' 'NR > 1 && sprintf(\"%.3f\", \$1) == t { seen = 1; next } seen && \$16 != \"stopping\" && \$16 != \"idle\" { bad = 1 } END { exit !(seen && !bad) }' '$out/record.csv'"
check "the record ends at rest in idle" "tail -1 '$out/record.csv' | grep -q ',idle$'"
check "the last two rows command the same joints (at rest)" \
  "tail -2 '$out/record.csv' | cut -d, -f2-8 | uniq | wc -l | grep -qx 1"
check "the last stop the log reports is the $reason" \
  "grep 'stop: ' '$out/stderr.log' | tail -1 | grep -q 'stop: $reason'"
check "the log ends with the stop and the state it reached" \
  "grep -E '\\] (stop|state|path)' '$out/stderr.log' | tail -3 | tr '\\n' ' ' | grep -q 'stop: $reason.*state running -> stopping.*state stopping -> idle'"
if [ "$case" = sigterm ]; then
  check "weldctl says it stopped the run for the signal" "grep -q 'signal received in state running: stopping the run first' '$out/stderr.log'"
fi
check "no heap allocation during the run" "grep -q 'heap allocations during the run: 0' '$out/stdout.log'"
exit $fail
