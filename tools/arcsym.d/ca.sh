# help: the update CA whose signers sign RAUC bundles: ca init | ca issue NAME | ca list (ca --help)
# shellcheck shell=bash
#
# RAUC on the target trusts one certificate, the CA's (its keyring, /etc/rauc/ca.cert.pem in
# every release image); a bundle installs when its signer's certificate chains to it and was
# issued for code signing. Rotating the signing key is issuing a new signer: bundles it signs
# install on targets that already run, and the old signer's keep installing until their
# certificate expires. Keys are EC P-256, made and signed by OpenSSL; nothing here is in git.
# shellcheck source=tools/target/fwupdate.sh
source "$ARCSYM_ROOT/tools/target/fwupdate.sh"

ca_usage() {
  cat <<EOF
usage: tools/arcsym ca init [--days N]           make the CA (key and self-signed certificate)
       tools/arcsym ca issue NAME [--days N]     a signer: NAME.key.pem + NAME.cert.pem under the CA
       tools/arcsym ca list                      the CA and its signers, with subjects and dates
The directory is $(fw_ca_dir) (ARCSYM_CA_DIR overrides); tools/arcsym release signs
with signer "$(fw_rauc_signer)" (ARCSYM_RAUC_SIGNER or release --signer overrides).
EOF
}

# Refuse a CA directory inside the repository (test CAs under build/ are ignored by git).
ca_check_dir() {
  case "$(realpath -m "$1")" in
    "$ARCSYM_ROOT"/build/*) ;;
    "$ARCSYM_ROOT"/*) die "ca: $1 is inside the repository; keep signing keys out of it" ;;
  esac
}

# ca_issue DIR NAME DAYS: a P-256 key and a code-signing certificate for it under DIR's CA.
ca_issue() {
  local dir=$1 name=$2 days=$3 ext
  ext=$(mktemp)
  printf '%s\n' "basicConstraints=critical,CA:FALSE" "keyUsage=critical,digitalSignature" \
    "extendedKeyUsage=critical,codeSigning" "subjectKeyIdentifier=hash" \
    "authorityKeyIdentifier=keyid" >"$ext"
  if ! (umask 077 && openssl req -newkey ec -pkeyopt ec_paramgen_curve:P-256 -nodes \
      -keyout "$dir/$name.key.pem" -out "$dir/$name.csr" -subj "/O=arcsym/CN=$name" 2>/dev/null &&
    openssl x509 -req -in "$dir/$name.csr" -CA "$dir/ca.cert.pem" -CAkey "$dir/ca.key.pem" \
      -set_serial "0x$(openssl rand -hex 16)" -days "$days" -extfile "$ext" \
      -out "$dir/$name.cert.pem" 2>/dev/null); then
    rm -f "$ext" "$dir/$name.csr" "$dir/$name.key.pem" "$dir/$name.cert.pem"
    die "ca issue: openssl could not issue '$name'"
  fi
  rm -f "$ext" "$dir/$name.csr"
  chmod 0644 "$dir/$name.cert.pem"
}

cmd_ca() {
  local sub=${1:-} dir days=730 name=""
  [ $# -eq 0 ] || shift
  dir=$(fw_ca_dir)
  case "$sub" in
    init) days=3650 ;;
    issue)
      name=${1:-}
      [ $# -eq 0 ] || shift
      [[ $name =~ ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$ ]] && [ "$name" != ca ] ||
        die "ca issue: a signer NAME of letters, digits, '.', '_' and '-' (not 'ca'), not '$name'" ;;
    list) ;;
    -h|--help|help) ca_usage; return 0 ;;
    *) ca_usage >&2; die "ca: unknown subcommand '$sub'" ;;
  esac
  while [ $# -gt 0 ]; do
    case "$1" in
      --days)
        days=${2:?--days needs a number}
        shift
        [[ $days =~ ^[1-9][0-9]{0,4}$ ]] || die "ca: --days wants a whole number, not '$days'" ;;
      *) die "ca $sub: unknown argument '$1'" ;;
    esac
    shift
  done
  ca_check_dir "$dir"
  case "$sub" in
    init)
      [ ! -e "$dir/ca.key.pem" ] || die "ca init: $dir already holds a CA; refusing to replace it"
      mkdir -p "$dir" && chmod 0700 "$dir"
      (umask 077 && openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:P-256 -nodes \
        -keyout "$dir/ca.key.pem" -out "$dir/ca.cert.pem" -days "$days" \
        -subj "/O=arcsym/CN=arcsym update CA" \
        -addext "basicConstraints=critical,CA:TRUE" \
        -addext "keyUsage=critical,keyCertSign,cRLSign" 2>/dev/null) ||
        die "ca init: openssl could not make the CA"
      chmod 0644 "$dir/ca.cert.pem"
      log "ca: made the CA in $dir (ca.cert.pem is the targets' keyring; keep ca.key.pem offline)"
      ;;
    issue)
      [ -f "$dir/ca.key.pem" ] || die "ca issue: no CA in $dir (make one: tools/arcsym ca init)"
      [ ! -e "$dir/$name.key.pem" ] || die "ca issue: signer '$name' exists in $dir; pick another name"
      ca_issue "$dir" "$name" "$days"
      log "ca: issued signer '$name' ($dir/$name.cert.pem, valid $days days)"
      ;;
    list)
      [ -f "$dir/ca.cert.pem" ] || die "ca list: no CA in $dir (make one: tools/arcsym ca init)"
      local cert
      for cert in "$dir/ca.cert.pem" "$dir"/*.cert.pem; do
        [ "$cert" = "$dir/ca.cert.pem" ] || [ "${cert##*/}" != ca.cert.pem ] || continue
        printf '%-12s %s\n' "$(basename "$cert" .cert.pem)" \
          "$(openssl x509 -in "$cert" -noout -subject -enddate | tr '\n' ' ')"
      done | awk '!seen[$1]++'
      ;;
  esac
}
