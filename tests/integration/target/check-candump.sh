#!/usr/bin/env bash
# Host-side check of a candump -L log: check-candump.sh LOG ID... passes when the log holds
# exactly the given COB-IDs (hex, in order), one frame each, all on vcan0.
set -euo pipefail
log=$1
shift
[ -s "$log" ] || { echo "check-candump: $log is missing or empty" >&2; exit 1; }
mapfile -t got < <(sed -n 's/^([0-9.]*) vcan0 \([0-9A-Fa-f]*\)#.*/\1/p' "$log")
want=("$@")
if [ "${got[*]}" != "${want[*]}" ] || [ "$(wc -l <"$log")" -ne ${#want[@]} ]; then
  echo "check-candump: COB-IDs in $log: '${got[*]}', expected '${want[*]}'" >&2
  cat "$log" >&2
  exit 1
fi
echo "check-candump: ${#want[@]} frames with COB-IDs ${want[*]}"
