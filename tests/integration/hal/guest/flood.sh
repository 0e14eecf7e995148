# The same motion on a quiet bus, under a bus-rate flood, on a quiet bus again, and under a
# CPU-rate flood, all in one boot. Floods are cangen on the lowest-priority identifier 0x7FF
# with 8 random bytes:
#   bus rate: bursts of 18 every 1 ms gap (the gap stretches to ~2 ms in the qemu guest):
#             7-9 frames per ms, about what a saturated 1 Mbit/s bus carries (111-135 bits each),
#   cpu rate: -g 0, as fast as the guest can write (several times what any 1 Mbit/s bus holds).
# Heartbeat times are relaxed (100 ms / 500 ms) so that a stall of the whole qemu guest, which
# freezes the drives too, is not mistaken for a lost node: this test is about deadlines.
# Only SYNC frames are logged.
# shellcheck shell=sh
. /share/lib.sh
start_candump 080:7FF
start_emulator --rt-priority 70
ARGS="--iface vcan0 --demo 3 --heartbeat-ms 100 --consumer-ms 500"

# run NAME [cangen options]: one drive-master run, optionally under a flood; stops on failure.
run() {
  name=$1
  shift
  flood=""
  if [ $# -gt 0 ]; then
    cangen vcan0 -I 7FF -L 8 -D r -i "$@" &
    flood=$!
    sleep 0.3
  fi
  tx0=$(cat /sys/class/net/vcan0/statistics/tx_packets)
  # shellcheck disable=SC2086 # ARGS is a word list on purpose
  drive-master $ARGS > "/share/dm-$name.out" 2>&1
  rc=$?
  tx1=$(cat /sys/class/net/vcan0/statistics/tx_packets)
  [ -n "$flood" ] && kill "$flood" && wait "$flood" 2>/dev/null
  echo "vcan0_frames $((tx1 - tx0))" >> "/share/dm-$name.out"
  grep -E '^(result|lateness|counters|drive-master: ok)' "/share/dm-$name.out" | sed "s/^/$name: /"
  [ $rc = 0 ] || { cat "/share/dm-$name.out"; stop_all; exit 1; }
}

run quiet1
run busrate -g 1 -c 18
run quiet2
run cpurate -g 0
stop_all
exit 0
