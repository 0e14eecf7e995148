#!/bin/sh
# The bus tools' command lines as a user meets them: every refusal (a bad node list, a bad
# number list, an out-of-range value, an unknown or missing option) is exit 2 and exactly one
# line "TOOL: error: ... (see TOOL --help)"; --help is exit 0. Nothing here opens a bus: every
# refusal comes before the interface is touched.
# usage: tools_cli_test.sh PUMA_DRIVES DRIVE_MASTER CAN_RTT
set -u
puma=$1 master=$2 rtt=$3
fail=0
refused() {  # refused PATTERN -- command...
  pattern=$1
  shift 2
  err=$("$@" 2>&1 >/dev/null)
  got=$?
  tool=$(basename "$1")
  lines=$(printf '%s\n' "$err" | wc -l)
  if [ "$got" -ne 2 ] || [ "$lines" -ne 1 ] ||
    ! printf '%s\n' "$err" | grep -q -- "^$tool: error: .*$pattern.* (see $tool --help)\$"; then
    echo "FAIL: $* -> exit $got (want 2), $lines lines (want 1 with '$pattern'):"
    printf '%s\n' "$err" | sed 's/^/  | /'
    fail=1
  fi
}

refused "node ids are 1..127 (got 0)" -- "$puma" --iface vcan0 --nodes 0
refused "'x' is not a node id" -- "$puma" --iface vcan0 --nodes 1,x
refused "--initial-rad: expected 6 comma-separated numbers, got 2" -- "$puma" --iface vcan0 --initial-rad 1,2
refused "--initial-rad: 'nan' is not a finite number" -- "$puma" --iface vcan0 --initial-rad 0,0,nan,0,0,0
refused "--at SECONDS: 'soon' is not a finite number" -- "$puma" --iface vcan0 --at soon:arc
refused "--drop" -- "$puma" --iface vcan0 --drop 2
refused "--iface is required" -- "$puma"
refused "no-such" -- "$puma" --iface vcan0 --no-such
refused "node ids are 1..6 (got 7)" -- "$master" --iface vcan0 --demo 1 --nodes 1-7
refused "--cycle-ms" -- "$master" --iface vcan0 --demo 1 --cycle-ms 0
refused "--iface" -- "$master" --demo 1
refused "node ids are 1..6 (got 9)" -- "$rtt" --iface vcan0 --nodes 9
refused "'4-2': a range a-b needs a <= b" -- "$rtt" --iface vcan0 --nodes 4-2
refused "--cycles" -- "$rtt" --iface vcan0 --cycles 0
for tool in "$puma" "$master" "$rtt"; do
  if ! "$tool" --help >/dev/null 2>&1; then
    echo "FAIL: $tool --help exits non-zero"
    fail=1
  fi
done
[ "$fail" -eq 0 ] && echo "tools_cli: every refusal exit 2 and one line"
exit "$fail"
