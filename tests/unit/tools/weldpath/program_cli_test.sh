#!/usr/bin/env bash
# Exported paths and weld programs as a user meets them on the command line: the 5 mm/s
# quarter-saddle CSV that weldctl's configuration used to refuse at its first motion is
# accepted (and refused, with the fix named, without ramps); the example two-seam program passes
# check with its timeline of moves and arc events; bad programs are refused with file, line and
# reason; simulate of the program writes the robot's pictures.
# usage: program_cli_test.sh WELDPATH SOURCE_ROOT WORKDIR
set -uo pipefail
wp=$1 root=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
fail=0
check() { if eval "$2"; then echo "ok: $1"; else echo "FAIL: $1"; fail=1; fi; }
cfg="$root/firmware/config/weldctl.toml"
welds="$root/docs/examples/welds"

"$wp" check "$welds/quarter-saddle.csv" --config "$cfg" >"$work/saddle.txt" 2>&1; rc=$?
cat "$work/saddle.txt"
check "the quarter-saddle CSV passes check with weldctl's configuration" \
  "[ $rc -eq 0 ] && grep -q 'verdict: OK' '$work/saddle.txt'"
check "it is timed with the 0.5 s ramps (25.5 s)" "grep -q '6376 samples at 4 ms (25.50 s)' '$work/saddle.txt'"
"$wp" check "$welds/quarter-saddle.csv" --config "$cfg" --ramp-s 0 >"$work/noramp.txt" 2>&1; rc=$?
check "--ramp-s 0 is honoured for a CSV: refused at the first motion" \
  "[ $rc -eq 1 ] && grep -q 'REJECTED: sample 0: joint [0-9] acceleration' '$work/noramp.txt'"
check "the refusal names what would fix it" "grep -q 'fix: a longer ramp at t = 0.000 s, e.g. --ramp-s' '$work/noramp.txt'"

"$wp" check "$welds/two-seams.toml" >"$work/prog.txt" 2>&1; rc=$?
cat "$work/prog.txt"
check "the two-seam program passes check on the Puma cell" "[ $rc -eq 0 ] && grep -q 'verdict: OK' '$work/prog.txt'"
check "its timeline: approach, weld, retract, air move, ..." \
  "[ \$(grep -cE '^ +[0-9.]+ - +[0-9.]+ s  (approach|weld|retract|air move)' '$work/prog.txt') -eq 7 ]"
check "two arcs on and off" "[ \$(grep -c 'arc on ' '$work/prog.txt') -eq 2 ] && [ \$(grep -c 'arc off' '$work/prog.txt') -eq 2 ]"

# Bad programs: exit 1, one line FILE:LINE: reason, before anything is planned or moves.
bad() {  # bad NAME SED-EXPRESSION PATTERN
  sed -e "$2" "$welds/two-seams.toml" >"$work/$1.toml"
  "$wp" check "$work/$1.toml" >"$work/$1.out" 2>"$work/$1.err"; local rc=$?
  check "$1: exit 1, one line naming file, line and reason" \
    "[ $rc -eq 1 ] && [ \$(wc -l <'$work/$1.err') -eq 1 ] && grep -qE '$1.toml:[0-9]+: .*$3' '$work/$1.err'"
}
bad unknown-type 's/^type = "fillet"/type = "spot"/' 'type must be pipe-bride, saddle, fillet or points'
bad negative-speed 's/^speed_mm_s = 8/speed_mm_s = -8/' 'speed_mm_s must be in'
bad steep-angle 's/^work_angle_deg = 60 /work_angle_deg = 120 /' 'work_angle_deg must be in \[1, 90\]'
bad wide-weave 's/^amplitude_mm = 2 /amplitude_mm = 6 /' 'wider than the bead_width_mm'
# A third seam that welds the first one again.
awk '/^\[\[seam\]\]/ { n++ } n == 1' "$welds/two-seams.toml" >"$work/first-seam.toml"
bad overlap "\$r $work/first-seam.toml" 'overlapping arc segments'
bad unreachable 's/^start_mm = \[-40, 470, -590\]/start_mm = [-40, 2470, -590]/; s/^end_mm = \[40, 470, -590\]/end_mm = [40, 2470, -590]/' "out of the robot.s reach at the approach at s = 5.0 mm"
cat "$work"/*.err

"$wp" simulate --path "$welds/two-seams.toml" --out "$work/sim" >"$work/sim.txt" 2>&1; rc=$?
tail -12 "$work/sim.txt"
check "simulate runs the program (exit 0, limits respected)" "[ $rc -eq 0 ] && grep -q 'limits respected: yes' '$work/sim.txt'"
check "robot.png is a PNG" "head -c 8 '$work/sim/robot.png' | od -An -tx1 | grep -q '89 50 4e 47'"
check "robot.gif is a GIF" "head -c 6 '$work/sim/robot.gif' | grep -q GIF89a"
check "summary.json has the arc events" "grep -q '\"arc_on\"' '$work/sim/summary.json' && grep -q '\"arc_off\"' '$work/sim/summary.json'"
exit $fail
