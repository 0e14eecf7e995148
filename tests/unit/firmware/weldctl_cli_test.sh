#!/bin/sh
# weldctl's start-up verdicts on the host, where no CAN is needed because they come before the
# bus is touched: --check-config accepts a good file (exit 0) and refuses a bus the configured
# cycle would overload (exit 3, the bus-load report naming the load); a bad file is exit 2 with
# FILE:LINE; a bad command line is exit 2.
# usage: weldctl_cli_test.sh WELDCTL WORKDIR
set -u
weldctl=$1
dir=$2
mkdir -p "$dir"
fail=0
expect() {  # expect STATUS PATTERN -- command...
  want=$1 pattern=$2
  shift 3
  out=$("$@" 2>&1)
  got=$?
  if [ "$got" -ne "$want" ] || ! printf '%s\n' "$out" | grep -q -- "$pattern"; then
    echo "FAIL: $* -> exit $got (want $want), output lacks '$pattern':"
    printf '%s\n' "$out" | sed 's/^/  | /'
    fail=1
  else
    echo "ok: exit $want, '$pattern'"
  fi
}

printf '[bus]\ninterface = "vcan0"\n' >"$dir/vcan.toml"
expect 0 "weldctl: configuration OK" -- "$weldctl" --config "$dir/vcan.toml" --check-config
# Classical CAN at 125 kbit/s cannot carry six axes plus SYNC every 4 ms.
printf '[bus]\ninterface = "can0"\nbitrate = 125000\n' >"$dir/slow.toml"
expect 3 "refused: the configured cycle would overload the bus" -- \
  "$weldctl" --config "$dir/slow.toml" --check-config
expect 3 "weldctl: bus can0: " -- "$weldctl" --config "$dir/slow.toml" --check-config
# The same bus at 1 Mbit/s and 4 ms is within the 70 % limit.
printf '[bus]\ninterface = "can0"\nbitrate = 1000000\n' >"$dir/fast.toml"
expect 0 "weldctl: configuration OK" -- "$weldctl" --config "$dir/fast.toml" --check-config
# A refused file names its line; so does a missing one.
printf '[controller]\nk_null = "fast"\n' >"$dir/bad.toml"
expect 2 "configuration rejected: $dir/bad.toml:2:" -- "$weldctl" --config "$dir/bad.toml" --check-config
expect 2 "cannot open the configuration file" -- "$weldctl" --config "$dir/none.toml" --check-config
expect 2 "unknown argument '--no-such-option'" -- "$weldctl" --no-such-option
expect 2 "self-test-deadline goes with --self-test only" -- \
  "$weldctl" --config "$dir/vcan.toml" --self-test-deadline 30 --check-config
exit $fail
