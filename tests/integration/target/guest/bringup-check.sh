#!/bin/sh
# Runs inside the target (copied in with FILES): what init promises is there.
set -e
fail() { echo "bringup-check: $*"; exit 1; }
ip link show lo | grep -q 'UP' || fail "lo is down"
ip addr show eth0 | grep -q 'inet 10.0.2.15/24' || fail "eth0 has no 10.0.2.15/24"
ip route | grep -q '^default via 10.0.2.2 dev eth0' || fail "no default route via 10.0.2.2"
ip link show vcan0 | grep -q 'UP,LOWER_UP' || fail "vcan0 is not up"
for m in can can_raw can_dev vcan e1000; do
  grep -q "^$m " /proc/modules || fail "module $m is not loaded"
done
for p in busybox candump cansend cangen canbusload; do
  command -v "$p" >/dev/null || fail "$p is missing"
done
[ "$(hostname)" = arcsym-target ] || fail "hostname is $(hostname)"
mount | grep -q ' /tmp type tmpfs' || fail "/tmp is not a tmpfs"
echo "bringup-check: ok ($(uname -r))"
