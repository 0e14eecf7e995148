# help: configure and build a preset: build [release|debug] [TARGET...] (default release; debug builds only what its suite runs; TARGETs: only those)
# shellcheck shell=bash
cmd_build() {
  local preset=${1:-release}
  case "$preset" in release|debug) ;; *) die "build: unknown preset '$preset' (release|debug)" ;; esac
  [ $# -eq 0 ] || shift
  cmd_setup
  cmake --preset "$preset" >/dev/null
  if [ $# -gt 0 ]; then
    cmake --build --preset "$preset" -j"$(nproc)" --target "$@"
  else
    cmake --build --preset "$preset" -j"$(nproc)"
  fi
}

# The release build of what the target image takes and what drives it from the host, not the
# test suite: every program of build/release/target-manifest.txt (written when the tree is
# configured, so a program added to the image is built here without a change) and weldpath
# (it resolves the URDF cells for the image, and predicts, sends and compares the run).
build_target_programs() {
  cmd_setup
  cmake --preset release >/dev/null
  local dir="$ARCSYM_ROOT/build/release" prog
  local -a targets=(tools/weldpath/weldpath)
  # The manifest names the programs' files; ninja builds a file by its path in the build tree.
  while IFS= read -r prog; do
    [ -z "$prog" ] || targets+=("$(realpath -m --relative-to="$dir" "$prog")")
  done <"$dir/target-manifest.txt"
  cmake --build --preset release -j"$(nproc)" --target "${targets[@]}"
}
