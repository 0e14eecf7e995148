# help: the whole suite: set-up, release build and all tests, the sanitizer build's unit tests, a brief fuzz
cmd_test() {
  cmd_build release
  log "test: release suite (unit, integration, target)"
  ctest --preset release -j"$(nproc)"
  cmd_build debug
  log "test: debug suite under AddressSanitizer + UndefinedBehaviorSanitizer (unit tests)"
  ctest --preset debug -j"$(nproc)"
  log "test: every fuzz harness briefly (clang-16, ASan + UBSan; fails on any finding)"
  cmd_fuzz --seconds 6
}
