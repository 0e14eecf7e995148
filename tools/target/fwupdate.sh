# Sourced by the flash-style update commands (keygen, release, target-disk, deploy, target-boot,
# disk-status): where the signing key lives, what the target is called, and the arcsym-fw program.
# shellcheck shell=bash

# The one target these bundles are for: a bundle naming another is refused by deploy.
FW_COMPATIBLE=arcsym-puma560-qemu-x86_64

# The user's arcsym configuration directory, where keys live by default; $1 names the variable
# that overrides the default when there is no HOME.
fw_config_dir() {
  if [ -n "${XDG_CONFIG_HOME:-}" ]; then
    printf '%s\n' "$XDG_CONFIG_HOME/arcsym"
  elif [ -n "${HOME:-}" ]; then
    printf '%s\n' "$HOME/.config/arcsym"
  else
    die "no HOME: set $1"
    return 1
  fi
}

# Default key prefix: PREFIX.key (private) and PREFIX.pub, outside the repository.
fw_key_prefix() {
  if [ -n "${ARCSYM_SIGNING_KEY:-}" ]; then
    printf '%s\n' "${ARCSYM_SIGNING_KEY%.key}"
  else
    local dir
    dir=$(fw_config_dir ARCSYM_SIGNING_KEY=/path/to/key.key) || return 1
    printf '%s\n' "$dir/signing"
  fi
}

# Path of arcsym-fw, built first if the release build lacks it.
fw_tool() {
  local exe="$ARCSYM_ROOT/build/release/tools/fwupdate/arcsym-fw"
  if [ ! -x "$exe" ]; then
    log "building arcsym-fw (release preset)"
    cmd_setup >&2
    cmake --preset release >/dev/null
    cmake --build build/release --target arcsym-fw >&2 || die "arcsym-fw did not build"
  fi
  printf '%s\n' "$exe"
}

# The update CA's directory (tools/arcsym ca): ca.key.pem, ca.cert.pem, and one NAME.key.pem +
# NAME.cert.pem per signer it issued. Outside the repository, as the signing key is.
fw_ca_dir() {
  if [ -n "${ARCSYM_CA_DIR:-}" ]; then
    printf '%s\n' "$ARCSYM_CA_DIR"
  else
    local dir
    dir=$(fw_config_dir ARCSYM_CA_DIR=/path/to/ca) || return 1
    printf '%s\n' "$dir/ca"
  fi
}

# The signer a release's RAUC bundle is signed by: ARCSYM_RAUC_SIGNER, else "release".
fw_rauc_signer() {
  printf '%s\n' "${ARCSYM_RAUC_SIGNER:-release}"
}

# A system.conf for RAUC on the host (rauc bundle / info): it trusts CA certificate $1 and
# checks signers for code signing, as the target's does (firmware/target/rauc/system.conf).
fw_rauc_host_conf() {
  printf '[system]\ncompatible=%s\nbootloader=noop\n\n[keyring]\npath=%s\ncheck-purpose=codesign\n' \
    "$FW_COMPATIBLE" "$1"
}
