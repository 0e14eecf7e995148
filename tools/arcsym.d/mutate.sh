# help: mutation testing against ctest -L unit: mutate [--budget-min N] [--only K,...] [--generated N] [--keep-copy]
# shellcheck shell=bash
#
# Each mutant is one deliberate slip in the method's code: the curated ones of
# tools/mutate/curated.txt (the gain, W, theta-bar, the null-space sign, the LQ pivot floor, the
# Jacobian, the limit margin and the stop bounds, the CiA 402 decoding, the encoder scale), then
# --generated N operator mutants spread over the same files (< and <=, + and -, a constant
# scaled). Every mutant is applied to a copy of the tree (build/mutate/tree; the checkout is
# never touched), built (the host suite's targets) and run against `ctest -L unit` (no qemu)
# without the pinned trajectory checksums (MUTATE_PINNED), stopping at the first failure. A
# mutant is killed when a test that knows the right answer fails; one that only the pinned
# checksums notice counts as survived (the report says so); one that does not compile does
# not count. The report, build/mutate/
# report.md, lists each with file:line, what it breaks and the test that caught it, and the
# score of each list. Mutants start until --budget-min minutes have passed (default 90); the
# rest are listed as not run.

mutate_usage() {
  cat <<'EOF'
usage: tools/arcsym mutate [--budget-min N] [--only K[,K...]] [--generated N] [--keep-copy]
  --budget-min N   start no mutant after N minutes (default 90; the report lists the rest)
  --only K,...     only these curated mutants (numbers as the report gives them)
  --generated N    also N operator mutants over the curated files (default 0)
  --keep-copy      keep build/mutate/tree from the last run (its build is reused, faster)
EOF
}

# The files the generated mutants are spread over: the method, the supervision, the CANopen
# state, bring-up and master, the intake server, the program planner, the update's install policy.
MUTATE_FILES=(
  kinematics/src/redundancy.cpp kinematics/src/controller.cpp kinematics/src/lq_solver.cpp
  kinematics/src/kinematics.cpp kinematics/src/initial_configuration.cpp
  firmware/src/supervisor.cpp firmware/src/path_step.cpp firmware/src/path_validator.cpp
  firmware/src/weld_controller.cpp hal/src/canopen/cia402.cpp hal/src/joint_encoder.cpp
  hal/src/canopen/bring_up.cpp hal/src/canopen/master.cpp firmware/src/intake_server.cpp
  firmware/src/intake_server_path.cpp tools/weldpath/src/program_plan.cpp
  tools/fwupdate/src/install_protocol.cpp
)

# The tests that pin a trajectory's bits instead of knowing a right answer: any change of the
# arithmetic fails them, so a kill by them alone says nothing of what the suite knows.
MUTATE_PINNED='^weldpath\.checksums$'

# mutate_once FILE TEXT: status 0 when TEXT (literal) occurs exactly once in FILE.
mutate_once() {
  local text rest
  text=$(<"$1") || return 1
  rest=${text//"$2"/}
  [ $(((${#text} - ${#rest}) / ${#2})) -eq 1 ]
}

# mutate_replace FILE FROM TO: FROM (literal, exactly once in FILE) becomes TO; status 1 otherwise.
mutate_replace() {
  local file=$1 from=$2 to=$3 text
  mutate_once "$file" "$from" || return 1
  text=$(<"$file")
  printf '%s\n' "${text/"$from"/"$to"}" >"$file"
}

# The generated mutants: "FILE | LINE | FROM | TO" for every N-th candidate line (code, not a
# comment) of MUTATE_FILES holding one of the operators, spread evenly over all candidates.
mutate_generate() {
  local want=$1 tree=$2
  [ "$want" -gt 0 ] || return 0
  local f
  for f in "${MUTATE_FILES[@]}"; do
    awk -v file="$f" '
      /^[ \t]*\/\// || /^#/ { next }
      {
        code = $0; sub(/\/\/.*/, "", code)
        if (index(code, " <= ")) { print file " | " NR " |  <=  |  < "; next }
        if (index(code, " < ") && code !~ /<[a-zA-Z0-9_:, ]*>/) { print file " | " NR " |  <  |  <= "; next }
        if (index(code, " + ")) { print file " | " NR " |  +  |  - "; next }
        if (index(code, " - ")) { print file " | " NR " |  -  |  + "; next }
        if (match(code, /[^a-zA-Z_0-9.][0-9]+\.[0-9]+/)) {
          c = substr(code, RSTART + 1, RLENGTH - 1)
          if (c + 0 != 0) print file " | " NR " | " c " | (2.0 * " c ")"  # 0 scaled is still 0
        }
      }' "$tree/$f"
  done | awk -v want="$want" '{ line[NR] = $0 } END {
      if (NR == 0) exit
      step = NR / want; if (step < 1) step = 1
      for (i = 1; i <= NR && n < want; i += step) { print line[int(i)]; n++ } }'
}

# mutate_line FILE LINE FROM TO: the first FROM on LINE becomes TO; status 1 when LINE has none.
mutate_line() {
  local file=$1 n=$2 from=$3 to=$4
  awk -v n="$n" -v from="$from" -v to="$to" '
    NR == n { i = index($0, from); if (i == 0) exit 1
              $0 = substr($0, 1, i - 1) to substr($0, i + length(from)) }
    { print }' "$file" >"$file.mutant" && mv "$file.mutant" "$file"
}

cmd_mutate() {
  local budget=90 only="" generated=0 keep=0
  while [ $# -gt 0 ]; do
    case "$1" in
      --budget-min) budget=${2:?--budget-min needs minutes}; shift ;;
      --only) only=${2:?--only needs mutant numbers}; shift ;;
      --generated) generated=${2:?--generated needs a count}; shift ;;
      --keep-copy) keep=1 ;;
      -h|--help) mutate_usage; return 0 ;;
      *) die "mutate: unknown option '$1' (see mutate --help)" ;;
    esac
    shift
  done
  [[ $budget =~ ^[0-9]+$ ]] || die "mutate: --budget-min wants whole minutes, not '$budget'"
  [[ $generated =~ ^[0-9]+$ ]] || die "mutate: --generated wants a count, not '$generated'"
  local work="$ARCSYM_ROOT/build/mutate" list="$ARCSYM_ROOT/tools/mutate/curated.txt"
  local tree="$work/tree"
  local bld="$tree/build/release"
  cmd_setup

  # The mutants: curated (checked to apply to the checkout as it is), then generated.
  local -a kind=() mfile=() mline=() mfrom=() mto=() mwhat=()
  local f a b w n=0
  while IFS= read -r line; do
    case "$line" in '#'*|'') continue ;; esac
    n=$((n + 1))
    # Fields split at " | " only: the code itself may hold "|" and "||".
    IFS=$'\x1f' read -r f a b w <<<"${line// | /$'\x1f'}"
    if [ -n "$only" ] && [[ ",$only," != *",$n,"* ]]; then continue; fi
    [ -f "$ARCSYM_ROOT/$f" ] || die "mutate: curated mutant $n: no file $f"
    mutate_once "$ARCSYM_ROOT/$f" "$a" ||
      die "mutate: curated mutant $n no longer applies: '$a' is not exactly once in $f (update $list)"
    local ln
    ln=$(grep -nF -- "$a" "$ARCSYM_ROOT/$f" | head -1 | cut -d: -f1)
    kind+=("curated $n"); mfile+=("$f"); mline+=("$ln"); mfrom+=("$a"); mto+=("$b"); mwhat+=("$w")
  done <"$list"

  log "mutate: copying the tree to $tree"
  mkdir -p "$work"
  [ "$keep" -eq 1 ] || rm -rf "$tree"
  mkdir -p "$tree"
  # Tracked and untracked (not ignored) files: the checkout as it is, uncommitted work included.
  # Extracted with the time of now (-m), so a file a mutant left in a kept copy is rebuilt.
  (cd "$ARCSYM_ROOT" && git ls-files -z -co --exclude-standard) |
    (cd "$ARCSYM_ROOT" && tar --null -T - -cf -) | tar -xmf - -C "$tree"
  # What the report is about: the commit copied, marked when the copy held uncommitted work.
  local copied
  copied=$(git -C "$ARCSYM_ROOT" rev-parse --short HEAD)
  git -C "$ARCSYM_ROOT" diff --quiet HEAD -- || copied="$copied with uncommitted changes"
  if [ "$generated" -gt 0 ]; then
    local g=0
    while IFS= read -r line; do
      IFS=$'\x1f' read -r f ln a b <<<"${line// | /$'\x1f'}"
      g=$((g + 1))
      kind+=("generated $g"); mfile+=("$f"); mline+=("$ln"); mfrom+=("$a"); mto+=("$b")
      mwhat+=("line $ln: '${a# }' -> '${b# }'")
    done < <(mutate_generate "$generated" "$tree")
  fi
  log "mutate: ${#kind[@]} mutants; building the copy (preset release, the host suite)"
  # With ccache, paths relative to the copy let it reuse the checkout's compilations.
  export CCACHE_BASEDIR="$tree"
  (cd "$tree" && cmake --preset release >/dev/null && cmake --build "$bld" -j"$(nproc)" --target arcsym_host_suite \
    >"$work/build.log" 2>&1) || die "mutate: the copy does not build: $work/build.log"
  log "mutate: the unit suite without a mutant"
  ctest --test-dir "$bld" -L unit -j"$(nproc)" >"$work/baseline.log" 2>&1 ||
    die "mutate: the unit suite fails without a mutant: $work/baseline.log"

  local start=$SECONDS i report="$work/report.md" rows="$work/rows.md"
  : >"$rows"
  local killed_c=0 survived_c=0 stillborn_c=0 killed_g=0 survived_g=0 stillborn_g=0 notrun=0
  for i in "${!kind[@]}"; do
    local k=${kind[$i]} file=${mfile[$i]} at=${mline[$i]} result t0=$SECONDS
    if [ $(((SECONDS - start) / 60)) -ge "$budget" ]; then
      printf '| %s | %s:%s | %s | not run (budget) | |\n' "$k" "$file" "$at" "${mwhat[$i]}" >>"$rows"
      notrun=$((notrun + 1))
      continue
    fi
    cp "$tree/$file" "$work/pristine"
    # Whatever ends this run (an error, ^C), the copy gets its file back.
    trap 'cp "'"$work/pristine"'" "'"$tree/$file"'"' EXIT
    if [[ $k == curated* ]]; then
      mutate_replace "$tree/$file" "${mfrom[$i]}" "${mto[$i]}" || die "mutate: $k did not apply"
    else
      mutate_line "$tree/$file" "$at" "${mfrom[$i]}" "${mto[$i]}" || die "mutate: $k did not apply"
    fi
    local by=""
    if ! cmake --build "$bld" -j"$(nproc)" --target arcsym_host_suite >"$work/mutant.build.log" 2>&1; then
      result="does not compile"
    elif ctest --test-dir "$bld" -L unit -E "$MUTATE_PINNED" -j"$(nproc)" --stop-on-failure \
      --timeout 300 >"$work/mutant.test.log" 2>&1; then
      result="SURVIVED"
      ctest --test-dir "$bld" -R "$MUTATE_PINNED" --timeout 300 >"$work/mutant.pinned.log" 2>&1 ||
        by="only the pinned checksums"
    else
      result="killed"
      # ctest's summary lines: "<TAB>  25 - Suite.Name (Failed)", or (SEGFAULT), (Timeout), ...
      by=$(sed -n -E 's/^[[:space:]]*[0-9]+ - (.*) \([A-Za-z ]+\)$/\1/p' "$work/mutant.test.log" |
        head -1 || true)
      [ -n "$by" ] || by="(ctest failed: $work/mutant.test.log)"
    fi
    cp "$work/pristine" "$tree/$file"
    trap - EXIT
    case "$k:$result" in
      curated*:killed) killed_c=$((killed_c + 1)) ;;
      curated*:SURVIVED) survived_c=$((survived_c + 1)) ;;
      curated*:*) stillborn_c=$((stillborn_c + 1)) ;;
      generated*:killed) killed_g=$((killed_g + 1)) ;;
      generated*:SURVIVED) survived_g=$((survived_g + 1)) ;;
      generated*:*) stillborn_g=$((stillborn_g + 1)) ;;
    esac
    printf '| %s | %s:%s | %s | %s | %s |\n' "$k" "$file" "$at" "${mwhat[$i]}" "$result" "$by" >>"$rows"
    log "mutate: $k ($file:$at): $result${by:+ by $by} ($((SECONDS - t0)) s)"
  done
  # The copy back as it was, for --keep-copy.
  cmake --build "$bld" -j"$(nproc)" --target arcsym_host_suite >/dev/null 2>&1 || true

  score() {  # score KILLED SURVIVED
    local total=$(($1 + $2))
    [ "$total" -gt 0 ] && printf '%d of %d killed (%d %%)' "$1" "$total" $((100 * $1 / total)) || printf 'none run'
  }
  {
    echo "# Mutation score ($(date -u +%Y-%m-%d), $copied)"
    echo
    local args="--budget-min $budget${only:+ --only $only}"
    [ "$generated" -eq 0 ] || args+=" --generated $generated"
    echo "\`tools/arcsym mutate $args\`: each"
    echo "mutant built and run against \`ctest -L unit -E '$MUTATE_PINNED'\` (stopping at the first"
    echo "failure) in a copy: a kill by the pinned checksums alone is not counted."
    echo
    echo "- curated: $(score "$killed_c" "$survived_c"), $stillborn_c not compiling"
    echo "- generated: $(score "$killed_g" "$survived_g"), $stillborn_g not compiling"
    [ "$notrun" -eq 0 ] || echo "- not run (budget): $notrun"
    echo "- $(((SECONDS - start) / 60)) min for the mutants on $(nproc) CPUs"
    echo
    echo "| mutant | where | what it breaks | result | caught by |"
    echo "|---|---|---|---|---|"
    cat "$rows"
  } >"$report"
  cat "$report"
  log "mutate: report in $report"
}
