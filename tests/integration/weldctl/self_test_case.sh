#!/usr/bin/env bash
# One host case of `weldctl --self-test` (the firmware half of the post-update health check),
# on in-process simulated drives unless the case says otherwise:
#   pass       the example configuration: exit 0, one `self-test passed:` line, at least a
#              second of samples followed, no heap allocation in the cycle
#   fault      the example configuration with a following-error bound (1e-6 rad) below one
#              encoder count of the drives (the simulated drives follow the cell's own speeds,
#              so only the feedback's quantisation can exceed it): the supervisor's
#              following-error check trips during the approach; exit 5, one
#              `self-test failed: controller fault: following error` line
#   fastapproach  approach_speed = 8 rad/s above max_velocity (2 rad/s): the configuration is
#              refused (the approach is supervised as the path is); exit 2, the reason names
#              approach_speed and max_velocity with the line, nothing run
#   badconfig  a configuration value out of range: exit 2, `self-test failed: configuration
#              rejected`, nothing run
#   nocan      a CAN interface that does not exist: exit 4, `self-test failed: cannot open CAN
#              interface` (the issue's rolled-back update)
# usage: self_test_case.sh WELDCTL EXAMPLE_CONFIG OUT_DIR CASE
set -uo pipefail
weldctl=$1 example=$2 out=$3 case=$4
rm -rf "$out" && mkdir -p "$out"
fail=0
check() { if eval "$2"; then echo "ok: $1"; else echo "FAIL: $1"; fail=1; fi; }

cfg="$out/weldctl.toml"
sim=--sim
case $case in
  pass) cp "$example" "$cfg" ;;
  fault) sed -e 's|^max_following_error_rad = .*|max_following_error_rad = 0.000001|' "$example" >"$cfg" ;;
  fastapproach) sed -e 's|^approach_speed = .*|approach_speed = 8.0|' "$example" >"$cfg" ;;
  badconfig) sed -e 's|^approach_speed = .*|approach_speed = 50.0|' "$example" >"$cfg" ;;
  nocan) sed -e 's|^interface = .*|interface = "arcsym-nocan0"|' "$example" >"$cfg"; sim= ;;
  *) echo "unknown case $case"; exit 2 ;;
esac

timeout 60 "$weldctl" --config "$cfg" $sim --self-test 1 >"$out/stdout.log" 2>"$out/stderr.log"
rc=$?
cat "$out/stdout.log"
verdicts=$(grep -c '^weldctl: self-test \(passed\|failed\):' "$out/stdout.log")
line=$(grep '^weldctl: self-test \(passed\|failed\):' "$out/stdout.log" | tail -1)
check "exactly one verdict line" "[ $verdicts -eq 1 ]"

case $case in
  pass)
    check "exit 0 (got $rc)" "[ $rc -eq 0 ]"
    check "the verdict is passed" "[[ \"\$line\" == 'weldctl: self-test passed: '* ]]"
    samples=$(sed -n 's/.* \([0-9][0-9]*\) samples followed.*/\1/p' <<<"$line")
    check "at least 1 s of 4 ms samples followed (${samples:-none})" "[ \"\${samples:-0}\" -ge 250 ]"
    check "an approach and a path phase ran" \
      "grep -Eq 'approach [1-9][0-9]* cycles .*path [1-9][0-9]* cycles' <<<\"\$line\""
    check "no heap allocation during the run" \
      "grep -q 'heap allocations during the run: 0\$' <<<\"\$line\""
    check "the controller logged the operator stop and came back to idle" \
      "grep -q 'stop: operator stop' '$out/stderr.log' && grep -q 'stopping -> idle' '$out/stderr.log'"
    ;;
  fault)
    check "exit 5 (got $rc)" "[ $rc -eq 5 ]"
    check "the verdict names the following error during the approach" \
      "[[ \"\$line\" == 'weldctl: self-test failed: controller fault: following error'*'during the approach'* ]]"
    check "the controller logged the fault" "grep -q 'state running -> fault' '$out/stderr.log'"
    ;;
  fastapproach)
    line_no=$(grep -n '^approach_speed' "$cfg" | cut -d: -f1)
    check "exit 2 (got $rc)" "[ $rc -eq 2 ]"
    check "the verdict names approach_speed, max_velocity and the line" \
      "[[ \"\$line\" == 'weldctl: self-test failed: configuration rejected: '*\"weldctl.toml:$line_no: supervision.approach_speed (8 rad/s\"*'exceeds the smallest supervision.max_velocity (2 rad/s'* ]]"
    check "nothing ran" "! grep -q 'cycle running' '$out/stdout.log'"
    ;;
  badconfig)
    check "exit 2 (got $rc)" "[ $rc -eq 2 ]"
    check "the verdict names the rejected value" \
      "[[ \"\$line\" == 'weldctl: self-test failed: configuration rejected: '*approach_speed* ]]"
    check "the usual message on stderr" "grep -q '^weldctl: configuration rejected: ' '$out/stderr.log'"
    check "nothing ran" "! grep -q 'cycle running' '$out/stdout.log'"
    ;;
  nocan)
    check "exit 4 (got $rc)" "[ $rc -eq 4 ]"
    check "the verdict names the interface" \
      "[[ \"\$line\" == 'weldctl: self-test failed: cannot open CAN interface arcsym-nocan0: '* ]]"
    check "the usual message on stderr" "grep -q '^weldctl: cannot open CAN interface arcsym-nocan0' '$out/stderr.log'"
    ;;
esac
[ $fail -eq 0 ] || { echo "--- stderr ---"; tail -20 "$out/stderr.log"; }
exit $fail
