# Sourced by the scripts that arcsym_add_target_test() generates (target_test.cmake): run one
# shellcheck shell=bash
# command in the target through `tools/arcsym target-run` and judge the result.
#
# target_test_main ROOT EXPECT_STATUS OUTPUT_REGEX ARTIFACT_DIR \
#   N_RUN RUN_ARGS... N_CMD CMD... N_CHECK CHECK...
# Empty OUTPUT_REGEX / ARTIFACT_DIR mean "no check" / "no share". Prints one verdict line.

target_test_fail() {
  printf 'target test FAILED: %s\n' "$*" >&2
  exit 1
}

target_test_main() {
  local root=$1 expect=$2 regex=$3 artifacts=$4
  shift 4
  local -a run_args=("${@:2:$1}")
  shift $(($1 + 1))
  local -a cmd=("${@:2:$1}")
  shift $(($1 + 1))
  local -a check=("${@:2:$1}")

  if [ -n "$artifacts" ]; then
    # Start from an empty directory so that a stale artefact cannot make a check pass.
    rm -rf "$artifacts"
    mkdir -p "$artifacts"
    run_args+=(--share "$artifacts")
  fi

  local out status=0
  out=$(mktemp)
  # shellcheck disable=SC2064 # expand $out now
  trap "rm -f '$out'" EXIT
  # tee keeps the command's output visible in ctest's log while it is checked afterwards.
  "$root/tools/arcsym" target-run "${run_args[@]}" -- "${cmd[@]}" | tee "$out" || status=${PIPESTATUS[0]}

  [ "$status" = "$expect" ] ||
    target_test_fail "target-run exited with $status, expected $expect"
  if [ -n "$regex" ] && ! grep -Eq -- "$regex" "$out"; then
    target_test_fail "the command's output does not match /$regex/"
  fi
  if [ ${#check[@]} -gt 0 ]; then
    (cd "$artifacts" && ARCSYM_ARTIFACTS=$artifacts "${check[@]}") ||
      target_test_fail "host check '${check[*]}' failed (artefacts in $artifacts)"
  fi
  echo "target test passed (exit status $status)"
}
