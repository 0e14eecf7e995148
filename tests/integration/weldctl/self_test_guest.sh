#!/bin/sh
# Inside the target: six emulated drives on vcan0 (CPU 1) resting at the configuration's home
# pose, then `weldctl --self-test 1` on CPU 0, as the post-update health check runs it. The
# example configuration with heartbeat 50/300 ms and a 0.1 rad following-error bound: the TCG
# guest stalls for up to ~100 ms on a loaded host. Exits with weldctl's status.
set -u
sed -e 's|^heartbeat_ms = .*|heartbeat_ms = 50|' -e 's|^heartbeat_timeout_ms = .*|heartbeat_timeout_ms = 300|' \
    -e 's|^max_following_error_rad = .*|max_following_error_rad = 0.1|' \
    /files/weldctl.toml >/tmp/weldctl.toml
home=$(sed -n 's/^theta *= *\[\(.*\)\].*/\1/p' /tmp/weldctl.toml | tr -d ' ')
taskset -c 1 puma-drives --iface vcan0 --initial-rad "$home" >/tmp/drives.log 2>&1 &
drives=$!
i=0
until grep -q '^ *vcan0 ' /proc/net/can/rcvlist_all 2>/dev/null; do
  i=$((i + 1)); [ $i -lt 100 ] || break; sleep 0.05
done
weldctl --config /tmp/weldctl.toml --self-test 1 2>&1
rc=$?
echo "weldctl-exit=$rc"
kill $drives 2>/dev/null
wait $drives 2>/dev/null
exit $rc
