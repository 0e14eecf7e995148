# help: build a signed, versioned release bundle of the target firmware (release --help)
# shellcheck shell=bash
#
# The bundle (tools/fwupdate/include/arcsym/fwupdate/bundle.hpp) holds Debian's kernel image as
# the package ships it, the project's initramfs (weldctl, the drive emulator, the emulated cell's
# configuration, the health check) with /etc/arcsym/release naming the version, and a manifest
# with every part's SHA-256, signed with Ed25519. Reproducible: every file in the image has a
# fixed time and owner, the cpio and the tar are written in sorted, fixed order, and the build
# id and creation time are the git commit's, so the same source gives the same bundle hash.
#
# That bundle is the slot image: what a slot holds and GRUB boots from. What a target installs
# is RAUC's bundle around it, arcsym-V.raucb (a squashfs with RAUC's manifest and the slot
# image, signed with CMS by a signer under the update CA, tools/arcsym ca). The image carries
# RAUC and the CA's certificate as its keyring. The squashfs is reproducible as well (fixed
# times); its CMS signature is not (ECDSA and the signing time), so two .raucb of one source
# differ in their last kilobyte only.

# shellcheck source=tools/target/fwupdate.sh
source "$ARCSYM_ROOT/tools/target/fwupdate.sh"

release_usage() {
  cat <<EOF
usage: tools/arcsym release [options]
  --version V     MAJOR.MINOR.PATCH (default: the VERSION file, $(cat "$ARCSYM_ROOT/VERSION"))
  --key FILE      Ed25519 private key (default $(fw_key_prefix).key; make one with keygen)
  --config FILE   weldctl configuration for the image (default firmware/target/weldctl.toml)
  --signer NAME   the update CA's signer of the RAUC bundle (default $(fw_rauc_signer), in $(fw_ca_dir))
  --out FILE      slot image path (default build/bundles/arcsym-V.bundle); the RAUC bundle
                  goes beside it, the .bundle suffix replaced by .raucb
EOF
}

cmd_release() {
  local version="" key="" config="" outfile="" signer=""
  while [ $# -gt 0 ]; do
    case "$1" in
      --version) version=${2:?--version needs MAJOR.MINOR.PATCH}; shift ;;
      --key) key=${2:?--key needs a file}; shift ;;
      --config) config=${2:?--config needs a file}; shift ;;
      --out) outfile=${2:?--out needs a file}; shift ;;
      --signer) signer=${2:?--signer needs a name}; shift ;;
      -h|--help) release_usage; return 0 ;;
      *) die "release: unknown argument '$1' (see release --help)" ;;
    esac
    shift
  done
  [ -n "$version" ] || version=$(tr -d ' \n' <"$ARCSYM_ROOT/VERSION")
  [[ $version =~ ^(0|[1-9][0-9]*)\.(0|[1-9][0-9]*)\.(0|[1-9][0-9]*)$ ]] ||
    die "release: version '$version' is not MAJOR.MINOR.PATCH"
  [ -n "$key" ] || key="$(fw_key_prefix).key"
  [ -f "$key" ] || die "release: no signing key at $key (make one: tools/arcsym keygen)"
  [ -n "$config" ] || config="$ARCSYM_ROOT/firmware/target/weldctl.toml"
  [ -f "$config" ] || die "release: $config: no such file"
  [ -n "$outfile" ] || outfile="$ARCSYM_ROOT/build/bundles/arcsym-$version.bundle"
  [ -n "$signer" ] || signer=$(fw_rauc_signer)
  local cadir raucb
  cadir=$(fw_ca_dir)
  [ -f "$cadir/ca.cert.pem" ] || die "release: no update CA in $cadir (make one: tools/arcsym ca init)"
  [ -f "$cadir/$signer.key.pem" ] && [ -f "$cadir/$signer.cert.pem" ] ||
    die "release: no signer '$signer' in $cadir (issue one: tools/arcsym ca issue $signer)"
  raucb="${outfile%.bundle}.raucb"

  local fw build_id created
  fw=$(fw_tool)
  cmd_target_image
  build_id=$(git -C "$ARCSYM_ROOT" rev-parse HEAD 2>/dev/null || echo unknown)
  created=$(git -C "$ARCSYM_ROOT" log -1 --format=%ct 2>/dev/null || echo 0)
  # A bundle from uncommitted sources says so: its build id names no commit exactly.
  git -C "$ARCSYM_ROOT" diff --quiet HEAD -- 2>/dev/null || build_id="$build_id-dirty"

  local pkg kroot krel out work
  pkg=$(target_kernel_package)
  kroot=$(target_kernel_fetch "$pkg")
  krel=$(target_kernel_release "$kroot")
  out=$(target_out_dir)
  mkdir -p "$(dirname "$outfile")"
  work=$(mktemp -d "$(dirname "$outfile")/.release.XXXXXX")
  # shellcheck disable=SC2064 # expand $work now
  trap "rm -rf '$work'" EXIT

  # The image's tree, copied under the image lock (a concurrent target-image may rebuild it).
  exec {lockfd}>"$out/.image.lock"
  flock "$lockfd"
  cp -a "$out/rootfs" "$work/rootfs"
  exec {lockfd}>&-
  install -m 0644 "$config" "$work/rootfs/etc/arcsym/weldctl.toml"
  printf 'VERSION=%s\nBUILD_ID=%s\nCOMPATIBLE=%s\nKERNEL=%s\n' "$version" "$build_id" \
    "$FW_COMPATIBLE" "$krel" >"$work/rootfs/etc/arcsym/release"
  target_add_updater "$work/rootfs" "$kroot" "$krel" "$cadir/ca.cert.pem"
  target_write_cpio "$work/rootfs" "$work/rootfs.cpio.gz"

  "$fw" bundle --kernel "$kroot/boot/vmlinuz-$krel" --rootfs "$work/rootfs.cpio.gz" \
    --version "$version" --compatible "$FW_COMPATIBLE" --build-id "$build_id" \
    --created "$created" --key "$key" --out "$outfile" || return 1

  # RAUC's bundle: its manifest names the one image, the slot image; RAUC adds its size and
  # SHA-256, signs, and verifies the signature against the CA before it keeps the file.
  mkdir -p "$work/rauc"
  ln "$outfile" "$work/rauc/slot.img" 2>/dev/null || cp "$outfile" "$work/rauc/slot.img"
  printf '[update]\ncompatible=%s\nversion=%s\nbuild=%s\n\n[bundle]\nformat=plain\n\n[image.rootfs]\nfilename=slot.img\n' \
    "$FW_COMPATIBLE" "$version" "$build_id" >"$work/rauc/manifest.raucm"
  touch -d "@$created" "$work/rauc/slot.img" "$work/rauc/manifest.raucm"
  fw_rauc_host_conf "$cadir/ca.cert.pem" >"$work/host.conf"
  rm -f "$raucb"
  rauc --conf="$work/host.conf" bundle --cert "$cadir/$signer.cert.pem" --key "$cadir/$signer.key.pem" \
    --keyring "$cadir/ca.cert.pem" --mksquashfs-args="-mkfs-time $created -all-time $created" \
    "$work/rauc" "$raucb" >"$work/rauc.log" 2>&1 || { cat "$work/rauc.log" >&2; die "release: rauc bundle failed"; }
  log "release: $raucb (RAUC bundle, signed by '$signer', $(( $(stat -c %s "$raucb") / 1024 )) KiB)"
}
