#!/usr/bin/env bash
# weldpath simulate as a user runs it: files written, errors on one line, repeatable output.
set -uo pipefail
exe=$1
work=$2
rm -rf "$work" && mkdir -p "$work"
fail=0
check() { if ! eval "$2"; then echo "FAIL: $1"; fail=1; else echo "ok: $1"; fi; }

# A bad argument: exit 2 and exactly one line on stderr.
"$exe" simulate --strategy sideways --out "$work/x" 2>"$work/err1"; rc=$?
check "unknown strategy exits 2" "[ $rc -eq 2 ]"
check "unknown strategy says so on one line" "[ \$(wc -l <'$work/err1') -eq 1 ] && grep -q strategy '$work/err1'"

"$exe" simulate --cycle-ms 3.3 --out "$work/x" 2>"$work/err2"; rc=$?
check "cycle not dividing the path exits 1 on one line" "[ $rc -eq 1 ] && [ \$(wc -l <'$work/err2') -eq 1 ]"

"$exe" simulate --theta-bar 1,2,x --out "$work/x" 2>"$work/err3"; rc=$?
check "malformed theta-bar is refused" "[ $rc -ne 0 ] && grep -q 'theta-bar' '$work/err3'"

# An unknown command: exit 2 and one line naming it and the commands, --help after it or not.
for args in "nonsense" "nonsense --help"; do
  # shellcheck disable=SC2086  # the words are the command line
  "$exe" $args >"$work/unknown.out" 2>"$work/unknown.err"; rc=$?
  check "weldpath $args exits 2" "[ $rc -eq 2 ]"
  check "weldpath $args names the unknown command on one line" "[ \$(wc -l <'$work/unknown.err') -eq 1 ] && grep -q \"unknown command 'nonsense' (commands: simulate, place, check\" '$work/unknown.err'"
  check "weldpath $args prints no help" "[ ! -s '$work/unknown.out' ]"
done

touch "$work/afile"
"$exe" simulate --out "$work/afile/sub" 2>"$work/err4"; rc=$?
check "unwritable output directory exits 1" "[ $rc -eq 1 ] && [ \$(wc -l <'$work/err4') -eq 1 ]"

# A real run at a coarse cycle, twice: same bits.
for n in 1 2; do
  "$exe" simulate --strategy mid --cycle-ms 40 --out "$work/run$n" >"$work/out$n" 2>&1 || { echo "FAIL: run $n"; cat "$work/out$n"; fail=1; }
done
check "trajectory header" "head -1 '$work/run1/trajectory.csv' | grep -qx 't,theta1,theta2,theta3,theta4,theta5,theta6,theta7,px,py,pz,qx,qy,qz'"
check "one row per cycle plus the final state" "[ \$(wc -l <'$work/run1/trajectory.csv') -eq 7002 ]"
check "summary has the required keys" "for k in strategy turns cycle_ms theta_bar joint_range_rad min_limit_margin_rad limits_respected max_position_error_m max_axis_error_rad cyclic_error_rad per_turn; do grep -q \"\\\"\$k\\\"\" '$work/run1/summary.json' || exit 1; done"
check "two runs are bit-identical" "cmp -s '$work/run1/trajectory.csv' '$work/run2/trajectory.csv'"
check "joints.png is a PNG" "head -c 8 '$work/run1/joints.png' | od -An -tx1 | grep -q '89 50 4e 47'"
check "task.png is a PNG" "head -c 8 '$work/run1/task.png' | od -An -tx1 | grep -q '89 50 4e 47'"
check "robot.png is a PNG" "head -c 8 '$work/run1/robot.png' | od -An -tx1 | grep -q '89 50 4e 47'"
check "robot.gif is a GIF" "head -c 6 '$work/run1/robot.gif' | grep -q GIF89a"
# The pictures are drawn at once from temporary files: none may be left behind.
check "only the run's own files are left" "[ \"\$(ls '$work/run1' | tr '\n' ' ')\" = 'joints.png robot.gif robot.png summary.json task.png trajectory.csv ' ]"
# Without the animation: the same files but robot.gif.
"$exe" simulate --strategy mid --cycle-ms 40 --no-animation --out "$work/still" >"$work/out3" 2>&1 || { echo "FAIL: --no-animation"; cat "$work/out3"; fail=1; }
check "--no-animation leaves robot.gif out" "[ \"\$(ls '$work/still' | tr '\n' ' ')\" = 'joints.png robot.png summary.json task.png trajectory.csv ' ]"
check "--no-animation says what it wrote" "grep -q 'summary.json,joints.png,task.png,robot.png}' '$work/out3'"
check "--no-animation changes no picture it draws" "cmp -s '$work/run1/joints.png' '$work/still/joints.png' && cmp -s '$work/run1/robot.png' '$work/still/robot.png'"
exit $fail
