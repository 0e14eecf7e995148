# Sourced by the guest scenarios (busybox sh inside the Linux target). Everything a scenario
# leaves for the host check goes to /share.
# shellcheck shell=sh

# Wait until a CAN socket of some program is registered on vcan0, so nothing is sent before
# it listens (candump and puma-drives both bind with receive filters).
wait_rcvlist() {
  i=0
  until grep -q '^ *vcan0 ' /proc/net/can/rcvlist_all 2>/dev/null; do
    i=$((i + 1))
    [ $i -lt 200 ] || { echo "guest: no CAN receiver registered" >&2; return 1; }
    sleep 0.05
  done
}

# start_candump [FILTER]: log vcan0 (optionally filtered, candump syntax). The log is written
# to the guest's RAM and copied to /share at the end: writing through virtio-9p while logging
# is slow enough that candump's socket queue would overflow and lose frames. candump runs at
# normal priority under two SCHED_FIFO programs, so it also gets a large (8 MiB) receive buffer
# to ride out the moments it is not scheduled; -d reports any frame it still loses (DROPCOUNT
# lines, which the host checks refuse).
start_candump() {
  candump -L -d -r 8388608 "vcan0${1:+,$1}" > /tmp/candump.log &
  CANDUMP_PID=$!
  wait_rcvlist
}

# start_emulator ARGS...: puma-drives with a control socket, waits until the socket exists
start_emulator() {
  puma-drives --iface vcan0 --control /tmp/pd.sock "$@" > /share/puma-drives.out 2>&1 &
  EMULATOR_PID=$!
  i=0
  until [ -S /tmp/pd.sock ]; do
    i=$((i + 1))
    [ $i -lt 200 ] || { echo "guest: puma-drives did not start" >&2; cat /share/puma-drives.out >&2; return 1; }
    sleep 0.05
  done
}

stop_all() {
  puma-drives --send /tmp/pd.sock status > /share/emulator-status.out 2>&1 || true
  [ -n "${EMULATOR_PID:-}" ] && kill "$EMULATOR_PID" 2>/dev/null
  # Give candump a moment to write the last frames before it is stopped.
  sleep 0.2
  [ -n "${CANDUMP_PID:-}" ] && kill "$CANDUMP_PID" 2>/dev/null
  wait 2>/dev/null
  [ -f /tmp/candump.log ] && cp /tmp/candump.log /share/candump.log
  return 0
}
