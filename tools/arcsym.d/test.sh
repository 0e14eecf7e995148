# help: the whole suite: set-up, release build and all tests, then the sanitizer build's unit tests
cmd_test() {
  cmd_build release
  log "test: release suite (unit, integration, target)"
  ctest --preset release -j"$(nproc)"
  cmd_build debug
  log "test: debug suite under AddressSanitizer + UndefinedBehaviorSanitizer (unit tests)"
  ctest --preset debug -j"$(nproc)"
}
