# help: configure and build a preset: build [release|debug] (default release; debug builds only what its suite runs)
cmd_build() {
  local preset=${1:-release}
  case "$preset" in release|debug) ;; *) die "build: unknown preset '$preset' (release|debug)" ;; esac
  cmd_setup
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j"$(nproc)"
}
