# help: the main job; for now the offline pipe-bride weld under the three strategies
cmd_demo() {
  cmd_build release >&2
  local exe="$ARCSYM_ROOT/build/release/tools/weldpath/weldpath"
  local out="$ARCSYM_ROOT/build/demo"
  local turns=${DEMO_TURNS:-2}
  mkdir -p "$out"
  local s
  for s in none mid mean; do
    log "demo: pipe-bride, strategy $s, $turns turn(s)"
    "$exe" simulate --path pipe-bride --strategy "$s" --turns "$turns" --out "$out/$s"
    echo
  done
  log "demo: pictures in $out/{none,mid,mean}/{joints,task}.png"
}
