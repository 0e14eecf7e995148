# help: the runs behind docs/reproduction.md, into build/repro (pictures copied to docs/img)
cmd_reproduce() {
  cmd_build release >&2
  local exe="$ARCSYM_ROOT/build/release/tools/weldpath/weldpath"
  local out="$ARCSYM_ROOT/build/repro"
  local img="$ARCSYM_ROOT/docs/img"
  mkdir -p "$out" "$img"
  "$exe" simulate --strategy none --turns 2 --out "$out/none"
  "$exe" simulate --strategy mid --turns 2 --out "$out/mid"
  "$exe" simulate --strategy mean --turns 3 --out "$out/mean"
  # The paper's own theta_Lambda, held fixed (no eq. 8 iteration), for comparison.
  "$exe" simulate --strategy mid --theta-bar 1.5707963267948966,-1.0471975511965976,3.141592653589793,0,1.0471975511965976,0 \
    --turns 3 --out "$out/paper-theta-lambda"
  local r
  for r in none mid mean paper-theta-lambda; do
    cp "$out/$r/joints.png" "$img/joints-$r.png"
    cp "$out/$r/task.png" "$img/task-$r.png"
  done
  log "reproduce: summaries in $out/*/summary.json, pictures in docs/img/"
}
