#!/bin/sh
# weldpath check as a user meets it: exit status 0 for a path weldctl would accept, 1 with the
# reason for one it would refuse, and one-line errors naming the line of a bad file.
# usage: check_cli_test.sh WELDPATH WORKDIR
set -u
weldpath=$1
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
  fi
}

# The paper's run without avoidance fits one turn; the mid strategy leaves joint 3's band.
expect 0 "verdict: OK" -- "$weldpath" check pipe-bride --strategy none --max-turns 2
expect 0 "turns possible within the limits minus the margin: 1 of 2" -- \
  "$weldpath" check pipe-bride --strategy none --max-turns 2
expect 1 "REJECTED: sample [0-9]*: joint 3 would reach" -- "$weldpath" check pipe-bride --max-turns 1
# Time-scaled without ramps: refused at the first sample; with ramps: accepted.
expect 1 "starting from rest: add a ramp" -- "$weldpath" check pipe-bride --strategy none --period 28 --max-turns 1
expect 0 "verdict: OK" -- "$weldpath" check pipe-bride --strategy none --period 28 --ramp-s 2 --max-turns 1

# An APT-CL seam: 40 mm along x near the pipe-bride's start, axis as the pipe-bride's.
cat > "$dir/seam.apt" <<'APT'
PARTNO/CHECK SEAM
$$ positions in millimetres (the default)
FEDRAT/600
GOTO/100.0,600.0,-590.0,-0.70710678,0.0,-0.70710678
GOTO/100.0,640.0,-590.0
FINI
APT
expect 0 "APT-CL, 2 GOTO points in mm" -- "$weldpath" check "$dir/seam.apt" --speed 0.01 --ramp-s 0.5
expect 0 "not closed" -- "$weldpath" check "$dir/seam.apt"
# The same seam's start 5 m away: unreachable.
sed 's/^GOTO\/100.0,600.0,-590.0/GOTO\/5000.0,600.0,-590.0/' "$dir/seam.apt" > "$dir/far.apt"
expect 1 "unreachable" -- "$weldpath" check "$dir/far.apt"
# A rejected open path has no pass to offer.
expect 1 "turns possible: none (the path is not closed, and its one pass is rejected)" -- \
  "$weldpath" check "$dir/far.apt"
if "$weldpath" check "$dir/far.apt" 2>&1 | grep -q "turns possible: 1 pass"; then
  echo "FAIL: check far.apt (rejected) still says 'turns possible: 1 pass'"
  fail=1
fi
# Given in metres read as millimetres, 100 m away: 2.8 hours at 10 mm/s, refused before sampling.
sed 's/^GOTO\/100.0,600.0,-590.0/GOTO\/100000.0,600.0,-590.0/' "$dir/seam.apt" > "$dir/metres.apt"
expect 1 "metres.apt: the path would run 9991 s; one path may run at most 3600 s" -- \
  "$weldpath" check "$dir/metres.apt"

# 47 mm in 25 ms: shorter than the default 0.5 s ramps, refused saying why and what retimes it;
# with --retime accepted, and the verdict says it was retimed.
printf 't,px,py,pz,qx,qy,qz\n0,0.1,0.6,-0.59,-1,0,-1\n0.025,0.1,0.647,-0.59,-1,0,-1\n' > "$dir/short.csv"
expect 1 "short.csv: the path lasts 0.025 s by its time column, shorter than its ramps.*--retime" -- \
  "$weldpath" check "$dir/short.csv"
expect 0 "verdict: OK, weldctl would accept this path; retimed (--retime): the path's 0.025 s run over 1 s" -- \
  "$weldpath" check "$dir/short.csv" --retime
# Its own timing (1.9 m/s from rest in 12 ms) is more than the joints take; the fix's longer
# ramp does not fit in the path, and the fix says what does.
expect 1 "fix: a longer ramp .* with --retime: the path lasts only 0.025 s" -- \
  "$weldpath" check "$dir/short.csv" --ramp-s 0.025

printf 't,px,py,pz,qx,qy,qz\n0,0.1,0.6,-0.59,-1,0,-1\n1,0.1,0.61,-0.59,-1,0,-1\n2,0.1,0.62,oops,-1,0,-1\n' > "$dir/bad.csv"
expect 1 "bad.csv:4: 'oops' is not a finite number" -- "$weldpath" check "$dir/bad.csv"
printf 'GOTO/1,2\n' > "$dir/bad.apt"
expect 1 "bad.apt:1: GOTO needs" -- "$weldpath" check "$dir/bad.apt"
exit $fail
