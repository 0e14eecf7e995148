#!/bin/sh
# Runs inside the Linux target for `tools/arcsym demo`: six emulated drives on vcan0 (CPU 1),
# weldctl on CPU 0 recording the executed trajectory into the share, until the run ends.
set -u
home=$(cat /files/home.txt)
taskset -c 1 puma-drives --iface vcan0 --initial-rad "$home" &
drives=$!
# The drives must hold their sockets before weldctl brings them up.
i=0
until grep -q '^ *vcan0 ' /proc/net/can/rcvlist_all 2>/dev/null; do
  i=$((i + 1)); [ $i -lt 100 ] || break; sleep 0.05
done
weldctl --config /files/weldctl.toml --record /share/executed.csv --exit-after-run
rc=$?
kill $drives 2>/dev/null
wait $drives 2>/dev/null
exit $rc
