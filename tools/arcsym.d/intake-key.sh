# help: make a key for weldctl's authenticated path intake: intake-key --out FILE (mode 0600; never commit it)
# shellcheck shell=bash

# intake_key_make FILE: 32 random bytes as 64 hex digits, created 0600, never overwriting.
intake_key_make() {
  local file=$1 hex
  [ -e "$file" ] && die "intake-key: $file exists (refusing to overwrite a key)"
  mkdir -p "$(dirname "$file")"
  hex=$(head -c 32 /dev/urandom | od -An -tx1 -v | tr -d ' \n')
  [ ${#hex} -eq 64 ] || die "intake-key: could not read 32 random bytes"
  (umask 077 && printf '%s\n' "$hex" >"$file") || die "intake-key: cannot write $file"
}

cmd_intake_key() {
  local out=""
  while [ $# -gt 0 ]; do
    case "$1" in
      --out) out=${2:?--out needs a file}; shift ;;
      -h|--help)
        cat <<'USAGE'
usage: tools/arcsym intake-key --out FILE
  Writes a new pre-shared key for weldctl's path intake (64 hex digits, mode 0600). Point
  weldctl at it with `key_file = "FILE"` in [server] of weldctl.toml, and give the same file to
  the clients: `weldpath send --key FILE`, `weldpath status --key FILE`. weldctl refuses a key
  file that group or others can read.
USAGE
        return 0 ;;
      *) die "intake-key: unknown argument '$1' (usage: intake-key --out FILE)" ;;
    esac
    shift
  done
  [ -n "$out" ] || die "intake-key: --out FILE is required"
  case "$(realpath -m "$out")" in
    "$ARCSYM_ROOT"/build/*) ;;  # test keys under build/ are ignored by git
    "$ARCSYM_ROOT"/*) die "intake-key: $out is inside the repository; keep keys out of it" ;;
  esac
  intake_key_make "$out"
  log "intake-key: wrote $out (mode 0600)"
}
