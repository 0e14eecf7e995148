# help: the Debian package (host tools, weldctl, libraries, headers, cells) into build/release/package
cmd_package() {
  cmd_build release
  (cd "$ARCSYM_ROOT/build/release" && cpack -G DEB)
  log "package: $(ls "$ARCSYM_ROOT"/build/release/package/arcsym_*.deb)"
}
