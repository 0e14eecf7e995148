# help: the API reference of the public headers (Doxygen) into build/release/docs/api/html
cmd_docs() {
  cmd_setup
  cmake --preset release >/dev/null
  cmake --build --preset release --target api-docs
  log "docs: $ARCSYM_ROOT/build/release/docs/api/html/index.html"
}
