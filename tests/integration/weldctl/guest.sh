#!/bin/sh
# Inside the target: six emulated drives on vcan0 (CPU 1, extra emulator arguments from
# /files/drive-args.txt, e.g. a fault to raise mid-run), weldctl on CPU 0 recording into the
# share, until the run ends (--exit-after-run), or, for a case without a run, until the host
# says it has seen what it needs (/share/host-done) and weldctl is stopped with SIGTERM.
# With /files/candump-filter (candump's id:mask list) the frames it passes are logged into
# /share/candump.log for the host's tshark (in RAM first: 9p writes are too slow to keep up).
set -u
. /etc/arcsym/emulated-drives.sh
home=$(cat /files/home.txt)
# drive-args.txt holds shell words, quotes allowed (e.g. --at "12:silence 3").
eval "set -- $(cat /files/drive-args.txt 2>/dev/null)"
if [ -s /files/candump-filter ]; then
  candump -L -d -r 8388608 "vcan0,$(cat /files/candump-filter)" >/tmp/candump.log &
  candump=$!
  i=0
  until grep -q '^ *vcan0 ' /proc/net/can/rcvlist_all 2>/dev/null || [ $i -ge 200 ]; do
    i=$((i + 1))
    sleep 0.05
  done
fi
start_drives /tmp/drives.log --initial-rad "$home" "$@" || { echo "weldctl-exit=none"; exit 1; }
weldctl --config /files/weldctl.toml --record /share/executed.csv --exit-after-run &
weldctl=$!
while kill -0 "$weldctl" 2>/dev/null; do
  [ -e /share/host-done ] && { kill -TERM "$weldctl"; break; }
  sleep 0.1
done
wait "$weldctl"
rc=$?
echo "weldctl-exit=$rc"
stop_drives
if [ -n "${candump:-}" ]; then
  kill "$candump" 2>/dev/null
  wait "$candump" 2>/dev/null
  cp /tmp/candump.log /share/candump.log
fi
cat /tmp/drives.log
exit 0
