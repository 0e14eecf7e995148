#!/usr/bin/env bash
# A TCP forward from 127.0.0.1 on the host reaches a server inside the target, the way weldpath
# will reach weldctl: the target serves one connection with busybox nc, the host connects
# through --fwd and must read the target's answer. Usage: port-forward-test.sh SOURCE_ROOT
set -euo pipefail
root=$1

# A port from this process id, away from the usual ones; qemu refuses a busy port, so retry.
for attempt in 1 2 3; do
  port=$((20000 + ($$ * 7 + attempt * 1009) % 20000))
  out=$(mktemp)
  # shellcheck disable=SC2016 # the $ are for the target's shell
  "$root/tools/arcsym" target-run --timeout 60 --fwd "$port:7000" -- \
    nc -l -p 7000 -e sh -c 'read line; echo "pong $line"' >"$out" &
  runner=$!
  # qemu accepts on the host port before the target listens (and then drops the connection),
  # so retry until the target's answer arrives.
  reply=""
  for _ in $(seq 200); do
    kill -0 "$runner" 2>/dev/null || break
    if exec 3<>"/dev/tcp/127.0.0.1/$port" 2>/dev/null; then
      echo ping >&3
      IFS= read -r -t 5 reply <&3 || true
      exec 3>&-
      [ -z "$reply" ] || break
    fi
    sleep 0.2
  done
  status=0
  wait "$runner" || status=$?
  cat "$out"
  if [ "$reply" = "pong ping" ] && [ "$status" = 0 ]; then
    rm -f "$out"
    echo "port forward: host got '$reply' from the target through 127.0.0.1:$port"
    exit 0
  fi
  rm -f "$out"
  echo "port forward: attempt $attempt on port $port failed (reply '$reply', target-run status $status)" >&2
done
exit 1
