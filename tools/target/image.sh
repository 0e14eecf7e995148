# Sourced by tools/arcsym.d/target-image.sh: assembling the target's root file system.
# shellcheck shell=bash
#
# The image is a cpio (newc, gzip) initramfs: the kernel unpacks it into RAM and runs /init, so
# the target needs no disk. Static programs go in as they are; dynamically linked ones (Debian's
# can-utils) bring the shared libraries that ldd names, at the same paths as on the host.

# The modules the target always loads (order is resolved from their dependencies), those it
# loads only for a --share (virtio-9p; virtio_pci is a module in Debian's kernel), and those for
# a boot from a slot of a target disk (virtio-blk: the disk holds the boot-selection record).
TARGET_MODULES_BASE=(can can-raw vcan e1000)
TARGET_MODULES_SHARE=(virtio_pci 9pnet_virtio 9p)
TARGET_MODULES_DISK=(virtio_pci virtio_blk)
# Booted by firmware and GRUB: the runner's files arrive by qemu's fw_cfg, the watchdog is
# i6300esb, GRUB's environment sits on the EFI system partition (FAT).
TARGET_MODULES_BOOT=(qemu_fw_cfg i6300esb vfat nls_cp437 nls_ascii nls_utf8)
# RAUC mounts a bundle (a squashfs) through a loop device before it installs it.
TARGET_MODULES_UPDATE=(loop squashfs)

# can-utils programs worth having on a CANopen bench; any that this host lacks are skipped.
TARGET_CAN_UTILS=(candump cansend cangen canbusload canplayer cansniffer cansequence cangw
  canfdtest log2asc asc2log log2long isotpsend isotprecv isotpdump)

# Copy a dynamically linked executable and its shared libraries (by ldd) under root $1.
target_copy_with_libs() {
  local root=$1 exe=$2 dest=$3
  install -D -m 0755 "$exe" "$root$dest"
  local lib
  # ldd prints "name => /path (addr)" or "/path (addr)" for the loader; vdso has no path.
  while IFS= read -r lib; do
    [ -e "$root$lib" ] || install -D -m 0755 "$(readlink -f "$lib")" "$root$lib"
  done < <(ldd "$exe" 2>/dev/null | sed -n 's/.*=> \(\/[^ ]*\) .*/\1/p; s/^[[:space:]]*\(\/[^ ]*\) (.*/\1/p')
}

# Copy modules $5... and their dependencies into root $1 and list them, in load order, in
# /etc/arcsym/modules.$4 (the init script insmods each line top to bottom).
target_install_modules() {
  local root=$1 moddir=$2 krel=$3 list=$4
  shift 4
  local order rel
  order=$(target_module_closure "$moddir" "$@")
  : >"$root/etc/arcsym/modules.$list"
  while IFS= read -r rel; do
    install -D -m 0644 "$moddir/$rel" "$root/lib/modules/$krel/$rel"
    printf '/lib/modules/%s/%s\n' "$krel" "$rel" >>"$root/etc/arcsym/modules.$list"
  done <<<"$order"
}

# Populate $1 (an empty directory) with the part of the root file system that changes only with
# the host's packages and the kernel: busybox, can-utils, modules. $2: unpacked kernel tree,
# $3: kernel release. Built once and reused, since its ~300 symlinks and ldd calls take seconds.
target_populate_base() {
  local root=$1 kroot=$2 krel=$3
  mkdir -p "$root"/{bin,sbin,usr/bin,usr/sbin,etc/arcsym,proc,sys,dev,tmp,run,share,root}
  mkdir -p "$root/lib/modules/$krel"

  # busybox and one symlink per applet, where busybox itself says the applet lives.
  install -m 0755 "$(command -v busybox)" "$root/bin/busybox"
  local applet
  while IFS= read -r applet; do
    [ -e "$root/$applet" ] || [ -L "$root/$applet" ] || ln -s /bin/busybox "$root/$applet"
  done < <("$root/bin/busybox" --list-full)

  # can-utils, from the host's Debian package, with their libraries.
  local tool exe
  for tool in "${TARGET_CAN_UTILS[@]}"; do
    exe=$(command -v "$tool") || continue
    target_copy_with_libs "$root" "$exe" "/usr/bin/$tool"
  done

  # Kernel modules, in dependency order; the init script insmods each list top to bottom.
  local moddir="$kroot/lib/modules/$krel"
  target_install_modules "$root" "$moddir" "$krel" base "${TARGET_MODULES_BASE[@]}"
  target_install_modules "$root" "$moddir" "$krel" share "${TARGET_MODULES_SHARE[@]}"
  target_install_modules "$root" "$moddir" "$krel" disk "${TARGET_MODULES_DISK[@]}"
  target_install_modules "$root" "$moddir" "$krel" boot "${TARGET_MODULES_BOOT[@]}"
  # GRUB's own editor of its environment block, as RAUC's GRUB backend calls it.
  target_copy_with_libs "$root" "$(command -v grub-editenv)" /usr/bin/grub-editenv

  printf 'arcsym-target\n' >"$root/etc/hostname"
  printf 'root:x:0:0:root:/root:/bin/sh\n' >"$root/etc/passwd"
  printf 'root:x:0:\n' >"$root/etc/group"
  printf '%s\n' "$krel" >"$root/etc/arcsym/kernel-release"
}

# The updater of a release image, on top of root $1 (made by target_populate_base from kernel
# tree $2, release $3): RAUC and its installer service on D-Bus's system bus, with the
# libraries they link, the modules a bundle mount needs, RAUC's system.conf and handlers, and
# the keyring: CA certificate $4, the one root that bundles must chain to. Only release images
# carry it (it adds ~10 MiB to the compressed rootfs); the images target-run boots without a
# disk do not need it.
target_add_updater() {
  local root=$1 kroot=$2 krel=$3 ca=$4 exe
  for exe in rauc dbus-daemon dbus-send; do
    command -v "$exe" >/dev/null || die "target-image: $exe is missing: run 'tools/arcsym setup'"
    target_copy_with_libs "$root" "$(command -v "$exe")" "/usr/bin/$exe"
  done
  install -D -m 0644 /usr/share/dbus-1/system.d/de.pengutronix.rauc.conf \
    "$root/usr/share/dbus-1/system.d/de.pengutronix.rauc.conf"
  target_install_modules "$root" "$kroot/lib/modules/$krel" "$krel" update "${TARGET_MODULES_UPDATE[@]}"
  local src=$ARCSYM_ROOT/firmware/target/rauc
  install -D -m 0644 "$src/system.conf" "$root/etc/rauc/system.conf"
  install -m 0644 "$src/dbus-system.conf" "$root/etc/rauc/dbus-system.conf"
  install -m 0755 "$src/pre-install" "$src/post-install" "$root/etc/rauc/"
  install -m 0755 "$src/update-service" "$root/etc/arcsym/update-service"
  install -m 0644 "$ca" "$root/etc/rauc/ca.cert.pem"
  # D-Bus clients look for the system bus under /var/run, as on any Debian system.
  mkdir -p "$root/var/lib"
  [ -e "$root/var/run" ] || ln -s /run "$root/var/run"
}

# The key of the target's authenticated path intake, made at the first image build of this tree
# (tools/arcsym.d/intake-key.sh) and carried as /etc/arcsym/intake.key; the host's weldpath
# reaches the guest's intake with `--key` this file.
target_intake_key() {
  printf '%s\n' "$ARCSYM_ROOT/build/target/intake.key"
}

# Add the project's part to root $1: the init script, the post-update health check (and the
# emulator start-up it shares with the guests of the demo and the tests) with the
# emulated cell's weldctl configuration, and the static programs that the build registered in
# manifest $2, into /bin.
target_add_project() {
  local root=$1 manifest=$2
  install -m 0755 "$ARCSYM_ROOT/firmware/target/init" "$root/init"
  install -m 0755 "$ARCSYM_ROOT/firmware/target/health-check" "$root/etc/arcsym/health-check"
  install -m 0755 "$ARCSYM_ROOT/firmware/target/boot-env" "$root/etc/arcsym/boot-env"
  install -m 0644 "$ARCSYM_ROOT/firmware/target/emulated-drives.sh" "$root/etc/arcsym/emulated-drives.sh"
  install -m 0644 "$ARCSYM_ROOT/firmware/target/weldctl.toml" "$root/etc/arcsym/weldctl.toml"
  install -m 0600 "$(target_intake_key)" "$root/etc/arcsym/intake.key"
  target_add_cells "$root" "$(dirname "$manifest")/tools/weldpath/weldpath"
  local prog
  while IFS= read -r prog; do
    [ -n "$prog" ] || continue
    [ -x "$prog" ] || die "target-image: $prog (from the target manifest) is missing: run 'tools/arcsym build'"
    if ldd "$prog" >/dev/null 2>&1; then
      log "target-image: warning: ${prog##*/} is dynamically linked; copying its libraries too"
      target_copy_with_libs "$root" "$prog" "/bin/${prog##*/}"
    else
      install -m 0755 "$prog" "$root/bin/"
    fi
  done <"$manifest"
}

# The shipped cells (firmware/cells/*.toml) into /etc/arcsym/cells of root $1, for weldctl and
# the drive emulator in the target. A cell that names a URDF goes in resolved by the host's
# weldpath $2 (its joints written out): the static target programs have no URDF reader. Paths
# are relative to the checkout, so the image does not depend on where it is.
target_add_cells() {
  local root=$1 weldpath=$2 cell name
  mkdir -p "$root/etc/arcsym/cells"
  for cell in firmware/cells/*.toml; do
    name=$(basename "$cell")
    if grep -q '^urdf *=' "$cell"; then
      [ -x "$weldpath" ] || die "target-image: $weldpath is missing (it resolves $cell): run 'tools/arcsym build'"
      (cd "$ARCSYM_ROOT" && "$weldpath" cell resolve --cell "$cell" --out "$root/etc/arcsym/cells/$name" 2>/dev/null) ||
        die "target-image: weldpath cell resolve failed on $cell"
    else
      install -m 0644 "$ARCSYM_ROOT/$cell" "$root/etc/arcsym/cells/$name"
    fi
  done
}

# Write root directory $1 as a gzip'd newc cpio to $2, byte-reproducibly: fixed mtimes, owner
# root, sorted names, device-independent inode numbers, no gzip timestamp.
target_write_cpio() {
  local root=$1 out=$2
  find "$root" -exec touch -h -d @0 {} +
  (cd "$root" && find . -print0 | LC_ALL=C sort -z |
    cpio --null --create --format=newc --owner=0:0 --reproducible --quiet) |
    gzip -n -6 >"$out.tmp"
  mv "$out.tmp" "$out"
}
