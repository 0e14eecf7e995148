# help: make the Ed25519 key that signs release bundles: keygen [--out PREFIX] (never commit it)
# shellcheck shell=bash
# shellcheck source=tools/target/fwupdate.sh
source "$ARCSYM_ROOT/tools/target/fwupdate.sh"

cmd_keygen() {
  local prefix=""
  while [ $# -gt 0 ]; do
    case "$1" in
      --out) prefix=${2:?--out needs a path prefix}; shift ;;
      -h|--help)
        echo "usage: tools/arcsym keygen [--out PREFIX]   (default $(fw_key_prefix); PREFIX.key + PREFIX.pub)"
        return 0 ;;
      *) die "keygen: unknown argument '$1'" ;;
    esac
    shift
  done
  [ -n "$prefix" ] || prefix=$(fw_key_prefix)
  case "$(realpath -m "$prefix")" in
    "$ARCSYM_ROOT"/build/*) ;;  # test keys under build/ are ignored by git
    "$ARCSYM_ROOT"/*) die "keygen: $prefix is inside the repository; keep signing keys out of it" ;;
  esac
  "$(fw_tool)" keygen --out "$prefix"
}
