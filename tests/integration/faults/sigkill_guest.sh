#!/bin/sh
# Inside the target: weldctl is killed with SIGKILL mid-weld, and the drives stop by their own
# heartbeat consumer (0x1016, which weldctl's bring-up writes): once the master's heartbeat has
# been silent for the consumer time, every drive raises EMCY 0x8130 and quick-stops.
# The weld is weldctl's self-test (its own streamed pipe-bride, no host). candump records the
# bus; the cut waits on events (the cycle running, 500 SYNCs on the bus, then the six EMCYs),
# each wait bounded. Prints one line per drive with the time from the master's last heartbeat to
# the drive's EMCY, then "sigkill: all six drives quick-stopped by their heartbeat consumer".
set -u
. /etc/arcsym/emulated-drives.sh
consumer_ms=300
sed -e 's|^heartbeat_ms = .*|heartbeat_ms = 50|' -e "s|^heartbeat_timeout_ms = .*|heartbeat_timeout_ms = $consumer_ms|" \
    -e 's|^max_following_error_rad = .*|max_following_error_rad = 0.1|' \
    /files/weldctl.toml >/tmp/weldctl.toml
home=$(sed -n 's/^theta *= *\[\(.*\)\].*/\1/p' /tmp/weldctl.toml | tr -d ' ')
candump -L vcan0 >/tmp/candump.log 2>&1 &
dump=$!
start_drives /tmp/drives.log --initial-rad "$home" -v || exit 1
weldctl --config /tmp/weldctl.toml --self-test 30 >/tmp/weldctl.log 2>&1 &
w=$!
i=0
until [ "$(grep -c ' 080#' /tmp/candump.log)" -ge 500 ]; do
  kill -0 $w 2>/dev/null || { echo "sigkill: weldctl ended before the cut:"; cat /tmp/weldctl.log; exit 1; }
  i=$((i + 1)); [ $i -le 1200 ] || { echo "sigkill: the cycle never ran 500 SYNCs"; exit 1; }
  sleep 0.05
done
kill -KILL $w
wait $w 2>/dev/null
echo "sigkill: weldctl killed with SIGKILL after $(grep -c ' 080#' /tmp/candump.log) SYNCs"
# Wait for the six EMCYs with code 0x8130 (little-endian 30 81) from nodes 1..6.
i=0
until [ "$(grep -cE ' 08[1-6]#3081' /tmp/candump.log)" -ge 6 ]; do
  i=$((i + 1)); [ $i -le 200 ] || break
  sleep 0.05
done
kill $dump 2>/dev/null
stop_drives
echo "--- weldctl ---"; cat /tmp/weldctl.log
echo "--- drives ---"; cat /tmp/drives.log
echo "--- bus ---"
# The master's last heartbeat (0x77F) and last frame, each node's EMCY 0x8130 after them.
awk -v consumer="$consumer_ms" '
  { t = substr($1, 2, length($1) - 2) + 0; split($3, f, "#"); id = f[1]; data = f[2] }
  id == "77F" { hb = t }
  id == "080" || id == "77F" || id ~ /^2/ || id == "000" { last = t }
  id ~ /^08[1-6]$/ && substr(data, 1, 4) == "3081" && !(id in seen) { seen[id] = t }
  END {
    n = 0; bad = 0
    for (k = 1; k <= 6; k++) {
      id = sprintf("08%d", k)
      if (!(id in seen)) { printf "sigkill: node %d: no EMCY 0x8130\n", k; bad = 1; continue }
      d = (seen[id] - hb) * 1000
      printf "sigkill: node %d: EMCY 0x8130 %.0f ms after the master'"'"'s last heartbeat (%.0f ms after its last frame; consumer time %d ms)\n", k, d, (seen[id] - last) * 1000, consumer
      if (seen[id] < last) { printf "sigkill: node %d raised it while the master was still sending\n", k; bad = 1 }
      else if (d < consumer) { printf "sigkill: node %d raised it before the consumer time\n", k; bad = 1 }
      else n++
    }
    exit (bad || n != 6)
  }' /tmp/candump.log
ok=$?
# The drives themselves: every node left Operation Enabled for the fault reaction.
for k in 1 2 3 4 5 6; do
  grep -qE "puma-drives: node $k -> (fault-reaction-active|fault|quick-stop-active)" /tmp/drives.log ||
    { echo "sigkill: node $k never reported a quick stop or fault reaction"; ok=1; }
done
[ $ok -eq 0 ] && echo "sigkill: all six drives quick-stopped by their heartbeat consumer"
exit 0
