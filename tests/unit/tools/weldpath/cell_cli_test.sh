#!/usr/bin/env bash
# The cell commands as a user runs them, on every shipped cell: cell show and its picture, fk
# against poses the makers publish, cell resolve giving the same robot, simulate of a path file on
# each robot, and one-line refusals of bad cells. Usage: cell_cli_test.sh WELDPATH CELLS_DIR WORK
set -uo pipefail
exe=$1 cells=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
fail=0
check() { if ! eval "$2"; then echo "FAIL: $1"; fail=1; else echo "ok: $1"; fi; }

# near A B TOL: every number of two JSON lines from weldpath fk agrees within TOL.
near() {
  paste <(grep -oE -- '-?[0-9.]+(e-?[0-9]+)?' <<<"$1") <(grep -oE -- '-?[0-9.]+(e-?[0-9]+)?' <<<"$2") |
    awk -v tol="$3" '{ d = $1 - $2; if (d < 0) d = -d; if (d > tol) bad = 1; n++ } END { exit bad || n != 12 }'
}

for cell in "$cells"/*.toml; do
  name=$(basename "$cell" .toml)
  "$exe" cell show --cell "$cell" --plot "$work/$name.png" >"$work/$name.show" 2>&1; rc=$?
  check "$name: cell show exits 0" "[ $rc -eq 0 ]"
  check "$name: cell show lists limits, torch and six drives" \
    "grep -q 'min limit' '$work/$name.show' && grep -q 'electrode axis' '$work/$name.show' && [ \$(grep -cE '^  [1-6] +[0-9]+ +[0-9]+ ' '$work/$name.show') -eq 6 ]"
  check "$name: the arm picture is a PNG" "head -c 8 '$work/$name.png' | od -An -tx1 | grep -q '89 50 4e 47'"
  "$exe" cell resolve --cell "$cell" --out "$work/$name.resolved.toml" 2>/dev/null
  for q in 0,0,0,0,0,0 0.3,-1.1,1.4,0.2,0.9,-0.6 -1.0,0.4,-0.5,2.0,-1.2,3.0; do
    a=$("$exe" fk --cell "$cell" --theta "$q")
    b=$("$exe" fk --cell "$work/$name.resolved.toml" --theta "$q")
    check "$name: the resolved cell has the same tool frame at $q" "near '$a' '$b' 1e-12"
    a=$("$exe" fk --cell "$cell" --theta "$q" --flange)
    b=$("$exe" fk --cell "$work/$name.resolved.toml" --theta "$q" --flange)
    check "$name: and the same flange at $q" "near '$a' '$b' 1e-12"
  done
done

# Poses the makers publish, from the command line: UR's DH table puts the UR5e's tool flange at
# (-0.8172, -0.2329, 0.0628) m at zero joints, flange z along the base's -y (R below); ABB's calibration position of the IRB 1600-10/1.45 puts tool0 at (0.815, 0, 1.1865) m.
ur=$("$exe" fk --cell "$cells/ur5e-torch.toml" --theta 0,0,0,0,0,0 --flange)
check "UR5e flange at zero joints is UR's" "near '$ur' '{\"p\": [-0.8172, -0.2329, 0.0628], \"R\": [[1, 0, 0], [0, 0, -1], [0, 1, 0]]}' 1e-12"
abb=$("$exe" fk --cell "$cells/irb1600-torch.toml" --theta 0,0,0,0,0,0 --flange)
check "IRB 1600 flange at zero joints is ABB's calibration position" \
  "near '$abb' '{\"p\": [0.815, 0, 1.1865], \"R\": [[0, 0, 1], [0, 1, 0], [-1, 0, 0]]}' 1e-12"
check "fk prints one line of JSON with p and R" "[ \$(wc -l <<<'$ur') -eq 1 ] && grep -q '^{\"p\": \[.*\], \"R\": \[\[' <<<'$ur'"

# A path file on every robot: 6 cm straight along the base x axis from the tool frame at home,
# the electrode held on its home axis (so the start is reachable by construction).
for cell in "$cells"/*.toml; do
  name=$(basename "$cell" .toml)
  home=$(awk '/^  home / { for (i = 2; i <= NF; i++) printf "%s%s", (i > 2 ? "," : ""), $i }' "$work/$name.show")
  pose=$("$exe" fk --cell "$cell" --theta "$home" --deg)
  read -r px py pz zx zy zz < <(grep -oE -- '-?[0-9.]+(e-?[0-9]+)?' <<<"$pose" | awk 'NR <= 3 { p[NR] = $1 } NR == 6 || NR == 9 || NR == 12 { z[++k] = $1 } END { print p[1], p[2], p[3], z[1], z[2], z[3] }')
  awk -v px="$px" -v py="$py" -v pz="$pz" -v zx="$zx" -v zy="$zy" -v zz="$zz" 'BEGIN {
    print "t,px,py,pz,qx,qy,qz"
    for (i = 0; i <= 60; i++) printf "%.2f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f\n", i * 0.1, px + 0.001 * i, py, pz, zx, zy, zz
  }' >"$work/$name.line.csv"
  "$exe" simulate --cell "$cell" --path "$work/$name.line.csv" --strategy mid --no-plots \
    --out "$work/$name.sim" >"$work/$name.sim.txt" 2>&1; rc=$?
  check "$name: simulate --path FILE runs (exit 0)" "[ $rc -eq 0 ]"
  check "$name: the weld is tracked (tip error < 1e-6 m)" \
    "awk -F': ' '/max_position_error_m/ { exit !(\$2 + 0 < 1e-6) }' '$work/$name.sim/summary.json'"
  check "$name: the summary names the cell" "grep -q '\"cell\": \"$name\"' '$work/$name.sim/summary.json'"
done

# Bad cells: exit 1, one line "FILE:LINE: reason".
sed 's/^node_id = 2$/node_id = 1/' "$cells/puma560-torch.toml" >"$work/dup.toml"
"$exe" cell show --cell "$work/dup.toml" >/dev/null 2>"$work/dup.err"; rc=$?
check "duplicate node ids: exit 1, one line naming file, line and the id" \
  "[ $rc -eq 1 ] && [ \$(wc -l <'$work/dup.err') -eq 1 ] && grep -qE 'dup.toml:[0-9]+: drive\[1\]\.node_id 1 is already' '$work/dup.err'"
printf '<robot name="x"><link name="a"/></robot>\n' >"$work/tiny.urdf"
sed -e 's/^dh = "standard"$/urdf = "tiny.urdf"\nbase_link = "a"\ntip_link = "b"/' -e '/^rows = \[/,/^\]/d' \
  "$cells/puma560-torch.toml" >"$work/tiny.toml"
"$exe" fk --cell "$work/tiny.toml" --theta 0,0,0,0,0,0 >/dev/null 2>"$work/tiny.err"; rc=$?
check "a URDF without the tip link: exit 1, one line naming the link" \
  "[ $rc -eq 1 ] && [ \$(wc -l <'$work/tiny.err') -eq 1 ] && grep -q 'no link \"b\" (the tip_link)' '$work/tiny.err'"
"$exe" fk --cell "$work/nonexistent.toml" --theta 0,0,0,0,0,0 >/dev/null 2>"$work/none.err"; rc=$?
check "a missing cell file: exit 1, says so" "[ $rc -eq 1 ] && grep -q 'cannot open the cell file' '$work/none.err'"
exit $fail
