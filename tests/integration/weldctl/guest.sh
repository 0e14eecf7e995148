#!/bin/sh
# Inside the target: six emulated drives on vcan0 (CPU 1, extra emulator arguments from
# /files/drive-args.txt, e.g. a fault to raise mid-run), weldctl on CPU 0 recording into the
# share, until the run ends.
set -u
home=$(cat /files/home.txt)
# drive-args.txt holds shell words, quotes allowed (e.g. --at "12:silence 3").
eval "set -- $(cat /files/drive-args.txt 2>/dev/null)"
taskset -c 1 puma-drives --iface vcan0 --initial-rad "$home" "$@" &
drives=$!
i=0
until grep -q '^ *vcan0 ' /proc/net/can/rcvlist_all 2>/dev/null; do
  i=$((i + 1)); [ $i -lt 100 ] || break; sleep 0.05
done
weldctl --config /files/weldctl.toml --record /share/executed.csv --exit-after-run $(cat /files/weldctl-args.txt 2>/dev/null)
rc=$?
echo "weldctl-exit=$rc"
kill $drives 2>/dev/null
wait $drives 2>/dev/null
exit 0
