# The same motion twice in one boot: on a quiet bus, then with cangen flooding vcan0 at full
# rate on the lowest-priority identifier (0x7FF, 8 random bytes). Only SYNCs are logged.
# shellcheck shell=sh
. /share/lib.sh
start_candump 080:7FF
start_emulator --rt-priority 70
drive-master --iface vcan0 --demo 3 > /share/dm-quiet.out 2>&1 || { cat /share/dm-quiet.out; stop_all; exit 1; }
tx0=$(cat /sys/class/net/vcan0/statistics/tx_packets)
cangen vcan0 -g 0 -I 7FF -L 8 -D r -i &
FLOOD_PID=$!
sleep 0.3
drive-master --iface vcan0 --demo 3 > /share/dm-flood.out 2>&1
status=$?
kill $FLOOD_PID
tx1=$(cat /sys/class/net/vcan0/statistics/tx_packets)
echo "vcan0 tx_packets during the flooded run: $((tx1 - tx0))" > /share/flood-stats.txt
cat /share/dm-quiet.out /share/dm-flood.out /share/flood-stats.txt
stop_all
exit $status
