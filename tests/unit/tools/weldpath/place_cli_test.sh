#!/usr/bin/env bash
# weldpath place as a user runs it: one-line errors, the files it promises, and a placement.json
# that `weldpath simulate --placement` reads back to the same theta_Lambda.
set -uo pipefail
exe=$1
work=$2
rm -rf "$work" && mkdir -p "$work"
fail=0
check() { if ! eval "$2"; then echo "FAIL: $1"; fail=1; else echo "ok: $1"; fi; }
fast=(--turns 2 --search-cycle-ms 70 --verify-cycle-ms 70 --lattice 1 --heatmap 3 --jobs 1 --margin 0
      --max-tip-error 1e-3 --max-axis-error 1e-3)

"$exe" place --out "$work/far" --bounds 3:4,3:4,0:0.1,0:0.1 --start 3.5,3.5,0,0 --max-evals 4 "${fast[@]}" --quiet 2>"$work/err1"; rc=$?
check "unreachable box exits 1" "[ $rc -eq 1 ]"
check "unreachable box says so on one line" "[ \$(wc -l <'$work/err1') -eq 1 ] && grep -q 'no placement in the searched box' '$work/err1'"

"$exe" place --out "$work/x" --bounds 0:1,0:1 --quiet 2>"$work/err2"; rc=$?
check "malformed bounds exit 1 on one line" "[ $rc -eq 1 ] && [ \$(wc -l <'$work/err2') -eq 1 ] && grep -q bounds '$work/err2'"

"$exe" place --out "$work/x" --path nowhere --quiet 2>"$work/err3"; rc=$?
check "unknown path exits 1 on one line" "[ $rc -eq 1 ] && [ \$(wc -l <'$work/err3') -eq 1 ]"

"$exe" place --out "$work/run" --bounds 0.15:0.25,-0.05:0.05,0.15:0.25,-0.1:0.1 --start 0.2,0,0.2,0 \
    --max-evals 8 "${fast[@]}" >"$work/out" 2>"$work/progress"; rc=$?
check "a feasible search exits 0" "[ $rc -eq 0 ] || { cat '$work/out' '$work/progress'; false; }"
check "progress goes to stderr" "grep -q 'place: nelder-mead' '$work/progress'"
check "prints the placement, theta_Lambda, margin and turns" "grep -q 'best placement' '$work/out' && grep -q 'theta_Lambda' '$work/out' && grep -q 'minimum joint-limit margin' '$work/out' && grep -q 'turns within limits: 2 of 2' '$work/out'"
check "placement.json has the promised keys" "for k in placement theta_lambda_rad objective min_limit_margin_rad turns_within_limits cyclic_error_rad evaluations algorithm; do grep -q \"\\\"\$k\\\"\" '$work/run/placement.json' || exit 1; done"
check "objective.png is a PNG" "head -c 8 '$work/run/objective.png' | od -An -tx1 | grep -q '89 50 4e 47'"
check "history.csv has a row per evaluation" "[ \$(wc -l <'$work/run/history.csv') -ge 2 ]"

"$exe" simulate --strategy mean --turns 2 --cycle-ms 70 --mean-iterations 300 --placement "$work/run/placement.json" --out "$work/sim" --no-plots >"$work/sim.out" 2>/dev/null; rc=$?
check "simulate reads placement.json" "[ $rc -eq 0 ] && grep -q 'limits respected: yes' '$work/sim.out'"
want=$(python3 -c "import json;print(' '.join('%.2f'%(v*57.29577951308232) for v in json.load(open('$work/run/placement.json'))['theta_lambda_rad']))")
got=$(grep 'theta-bar' "$work/sim.out" | awk '{print $3, $4, $5, $6, $7, $8}')
check "simulate reproduces theta_Lambda ($want)" "[ \"\$(echo $want)\" = \"\$(echo $got)\" ]"

"$exe" simulate --placement "$work/nothing.json" --out "$work/sim2" 2>"$work/err4"; rc=$?
check "missing placement.json exits 1 on one line" "[ $rc -eq 1 ] && [ \$(wc -l <'$work/err4') -eq 1 ]"
exit $fail
