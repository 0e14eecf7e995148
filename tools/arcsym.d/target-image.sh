# help: build the Linux target's kernel + initramfs under build/target/ (target-image [--force])
# shellcheck shell=bash
#
# Output: build/target/kernel and build/target/initramfs.cpio.gz, plus image.txt (what went in).
# The cpio is rebuilt only when an input changed (a fingerprint of every input file's path, size
# and mtime is kept in build/target/image.stamp), so calling this before every run costs ~0.1 s.

# shellcheck source=tools/target/kernel.sh
source "$ARCSYM_ROOT/tools/target/kernel.sh"
# shellcheck source=tools/target/image.sh
source "$ARCSYM_ROOT/tools/target/image.sh"

target_out_dir() {
  printf '%s\n' "$ARCSYM_ROOT/build/target"
}

# Print a digest of the named files' paths, sizes and mtimes (plain strings pass through).
target_fingerprint() {
  local f
  for f in "$@"; do
    if [ -e "$f" ]; then stat -L -c '%n %s %Y' "$f"; else printf '%s\n' "$f"; fi
  done | sha256sum | cut -d' ' -f1
}

# True when manifest $1 exists and every program it lists is there.
target_manifest_complete() {
  [ -f "$1" ] || return 1
  local prog
  while IFS= read -r prog; do
    [ -z "$prog" ] || [ -x "$prog" ] || return 1
  done <"$1"
}

cmd_target_image() {
  local force=0
  while [ $# -gt 0 ]; do
    case "$1" in
      --force) force=1 ;;
      -h|--help) echo "usage: tools/arcsym target-image [--force]"; return 0 ;;
      *) die "target-image: unknown argument '$1' (usage: target-image [--force])" ;;
    esac
    shift
  done

  local tool
  for tool in busybox cpio gzip qemu-system-x86_64 candump dpkg apt-get; do
    command -v "$tool" >/dev/null || { cmd_setup; break; }
  done
  command -v busybox >/dev/null || die "target-image: busybox not found (package busybox-static)"

  local out manifest
  out=$(target_out_dir)
  manifest=${ARCSYM_TARGET_MANIFEST:-$ARCSYM_ROOT/build/release/target-manifest.txt}
  # The manifest lists what the build will make; build if it or any program in it is missing.
  if ! target_manifest_complete "$manifest"; then
    log "target-image: building the release preset first (target programs missing)"
    cmd_build release >&2
    target_manifest_complete "$manifest" ||
      die "target-image: the release build did not produce every program in $manifest"
  fi
  mkdir -p "$out"

  # Concurrent runs (ctest -j) all ask for the image; one builds it, the others wait.
  exec {lockfd}>"$out/.image.lock"
  flock "$lockfd"

  local pkg kroot krel
  pkg=$(target_kernel_package)
  kroot=$(target_kernel_fetch "$pkg")
  krel=$(target_kernel_release "$kroot")

  # Fingerprints of every input, so that a change to any of them rebuilds what depends on it:
  # the base (kernel, busybox, can-utils, this recipe) and, on top, the project's programs.
  command -v grub-editenv >/dev/null || die "target-image: grub-editenv is missing: run 'tools/arcsym setup'"
  local -a base_inputs=("$kroot/boot/vmlinuz-$krel" "$(command -v busybox)" "$(command -v grub-editenv)"
    "$ARCSYM_ROOT/tools/target/image.sh" "$ARCSYM_ROOT/tools/target/kernel.sh")
  local prog
  for tool in "${TARGET_CAN_UTILS[@]}"; do
    prog=$(command -v "$tool") && base_inputs+=("$prog")
  done
  # The intake's key (server.key_file of the target's weldctl.toml): made for this build tree
  # once, never committed; the host's clients (demo, tests) use the same file.
  [ -f "$(target_intake_key)" ] || intake_key_make "$(target_intake_key)"
  local -a project_inputs=("$manifest" "$(target_intake_key)" "$ARCSYM_ROOT/firmware/target/init"
    "$ARCSYM_ROOT/firmware/target/health-check" "$ARCSYM_ROOT/firmware/target/boot-env"
    "$ARCSYM_ROOT/firmware/target/weldctl.toml"
    "$ARCSYM_ROOT/firmware/target/emulated-drives.sh" "$(dirname "$manifest")/tools/weldpath/weldpath"
    "$ARCSYM_ROOT"/firmware/cells/*)
  while IFS= read -r prog; do
    [ -n "$prog" ] && project_inputs+=("$prog")
  done <"$manifest"
  local base_stamp stamp
  base_stamp=$(target_fingerprint "${base_inputs[@]}")
  stamp=$(target_fingerprint "$base_stamp" "${project_inputs[@]}")

  if [ $force = 0 ] && [ -f "$out/initramfs.cpio.gz" ] && [ -f "$out/kernel" ] &&
    [ "$(cat "$out/image.stamp" 2>/dev/null)" = "$stamp" ]; then
    log "target-image: up to date ($out/initramfs.cpio.gz)"
    exec {lockfd}>&-
    return 0
  fi

  local kernel
  kernel=$(target_kernel_vmlinux "$kroot" "$krel")
  if [ -z "$kernel" ]; then
    log "target-image: warning: cannot unpack the kernel's xz payload (is xz-utils installed?); booting the compressed bzImage, ~2.5 s slower per boot"
    kernel="$kroot/boot/vmlinuz-$krel"
  fi
  if [ $force = 1 ] || [ ! -d "$out/base-root" ] || [ ! -f "$out/kernel" ] ||
    [ "$(cat "$out/base.stamp" 2>/dev/null)" != "$base_stamp" ]; then
    log "target-image: assembling the base (kernel $krel, busybox, can-utils)"
    rm -rf "$out/base-root" "$out/base.stamp"
    mkdir -p "$out/base-root"
    target_populate_base "$out/base-root" "$kroot" "$krel"
    # target-run boots build/target/kernel: the uncompressed ELF when it could be made (faster).
    # Replace atomically: a target-run that is booting keeps reading the old file.
    install -m 0644 "$kernel" "$out/kernel.tmp" && mv "$out/kernel.tmp" "$out/kernel"
    printf '%s\n' "$base_stamp" >"$out/base.stamp"
  fi

  local root="$out/rootfs"
  rm -rf "$root"
  cp -a "$out/base-root" "$root"
  target_add_project "$root" "$manifest"
  target_write_cpio "$root" "$out/initramfs.cpio.gz"
  {
    echo "kernel-package $pkg"
    echo "kernel-release $krel"
    echo "initramfs-bytes $(stat -c %s "$out/initramfs.cpio.gz")"
    echo "kernel-file $(basename "$kernel") $(stat -c %s "$out/kernel") bytes"
    echo "programs $(find "$root/bin" -maxdepth 1 -type f ! -name busybox -printf '%f ' | sort)"
    echo "modules $(sed 's|.*/||' "$root"/etc/arcsym/modules.* | tr '\n' ' ')"
  } >"$out/image.txt"
  printf '%s\n' "$stamp" >"$out/image.stamp"
  exec {lockfd}>&-
  log "target-image: wrote $out/initramfs.cpio.gz ($(( $(stat -c %s "$out/initramfs.cpio.gz") / 1024 )) KiB; kernel $out/kernel)"
}
