# help: offline weld simulation (weldpath simulate ...; see --help)
cmd_simulate() {
  local exe="$ARCSYM_ROOT/build/release/tools/weldpath/weldpath"
  [ -x "$exe" ] || cmd_build release >&2
  "$exe" simulate "$@"
}
