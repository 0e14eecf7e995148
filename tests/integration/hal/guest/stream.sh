# Six drives to Operation Enabled, stream the trajectory, compare final positions.
# shellcheck shell=sh
. /share/lib.sh
start_candump
start_emulator --rt-priority 70 --initial-rad "$(cat /share/initial.txt)"
# shellcheck disable=SC2046 # args.txt holds the trajectory options, split on purpose
drive-master --iface vcan0 $(cat /share/args.txt) > /share/drive-master.out 2>&1
status=$?
cat /share/drive-master.out
stop_all
exit $status
