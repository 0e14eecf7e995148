# Sourced by the target commands (target-disk, deploy, disk-status, target-boot): the boot chain
# of a target disk. The disk is GPT-partitioned: slots A and B are partitions 1 and 2 (each one
# bundle, a tar), partition 3 is the EFI system partition (FAT) with GRUB, built standalone from
# firmware/target/grub.cfg, and GRUB's environment block, where the A/B choice lives. The
# record and keyring sit in the gap between the GPT and slot A (disk_layout.hpp). No loop
# devices and no root: sfdisk writes the table into the file, mtools reads and writes the FAT.
# shellcheck shell=bash

BOOT_ESP_MIB=8
BOOT_GRUB_MODULES="part_gpt fat tar loadenv serial test echo halt reboot linux"

# The firmware qemu starts: Debian's OVMF (code read-only; each run gets its own variables).
BOOT_OVMF_CODE=/usr/share/OVMF/OVMF_CODE_4M.fd
# shellcheck disable=SC2034 # read by target-run.sh
BOOT_OVMF_VARS=/usr/share/OVMF/OVMF_VARS_4M.fd

boot_need_tools() {
  local t
  for t in grub-mkstandalone grub-editenv sfdisk mkfs.vfat mcopy; do
    command -v "$t" >/dev/null || die "$t is missing: run 'tools/arcsym setup' (grub-efi-amd64-bin, mtools, dosfstools, fdisk)"
  done
  [ -f "$BOOT_OVMF_CODE" ] || die "$BOOT_OVMF_CODE is missing: run 'tools/arcsym setup' (ovmf)"
}

# The standalone GRUB EFI image with grub.cfg inside, rebuilt when the configuration or GRUB
# changes; prints its path.
boot_grub_image() {
  local dir="$ARCSYM_ROOT/build/target/grub" cfg="$ARCSYM_ROOT/firmware/target/grub.cfg" stamp
  stamp=$( (sha256sum "$cfg" | cut -d' ' -f1; grub-mkstandalone --version; echo "$BOOT_GRUB_MODULES") | sha256sum | cut -d' ' -f1)
  if [ ! -f "$dir/BOOTX64.EFI" ] || [ "$(cat "$dir/stamp" 2>/dev/null)" != "$stamp" ]; then
    mkdir -p "$dir"
    # Only the modules the configuration uses, no fonts, locales or themes: ~1 MiB.
    grub-mkstandalone -O x86_64-efi --modules="$BOOT_GRUB_MODULES" \
      --install-modules="$BOOT_GRUB_MODULES normal" --locales= --fonts= --themes= \
      -o "$dir/BOOTX64.EFI.tmp" "boot/grub/grub.cfg=$cfg" || die "grub-mkstandalone failed"
    mv "$dir/BOOTX64.EFI.tmp" "$dir/BOOTX64.EFI"
    printf '%s\n' "$stamp" >"$dir/stamp"
  fi
  printf '%s\n' "$dir/BOOTX64.EFI"
}

# Whether DISK $1 carries the boot loader (a GPT with the EFI system partition).
boot_disk_has_loader() {
  sfdisk --dump "$1" 2>/dev/null | grep -q 'type=C12A7328-F81F-11D2-BA4B-00A0C93EC93B'
}

# The slot a deploy to DISK $1 writes (the record's inactive slot: not the good one).
boot_inactive_slot() {
  case $(boot_bootctl --disk "$1" status | sed -n 's/^good \([AB]\)$/\1/p') in
    A) echo B ;;
    *) echo A ;;
  esac
}

# Byte offset of the EFI system partition of DISK $1 (partition 3 of its GPT).
boot_esp_offset() {
  local start
  start=$(sfdisk --dump "$1" 2>/dev/null | sed -n 's/^[^ ]*3 : start= *\([0-9]*\),.*/\1/p')
  [ -n "$start" ] || die "$1: no EFI system partition (a disk from before the GRUB chain? make it again with tools/arcsym target-disk)"
  printf '%s\n' "$((start * 512))"
}

# Partition DISK $1 (made by arcsym-fw disk-create, slots of $2 bytes from 1 MiB) and put the
# boot loader on it: GPT with both slots, the EFI system partition after them, GRUB, and an
# environment block saying what the record says.
boot_disk_add_loader() {
  local disk=$1 slot_bytes=$2
  boot_need_tools
  local mib=$((1024 * 1024)) efi
  efi=$(boot_grub_image)
  local esp_start=$((mib + 2 * slot_bytes)) esp_bytes=$((BOOT_ESP_MIB * mib))
  # One more MiB after the ESP: the backup GPT lives in the disk's last 33 sectors.
  truncate -s $((esp_start + esp_bytes + mib)) "$disk"
  printf 'label: gpt\nfirst-lba: 2048\nstart=%d, size=%d, name=slot-A\nstart=%d, size=%d, name=slot-B\nstart=%d, size=%d, type=uefi, name=esp\n' \
    $((mib / 512)) $((slot_bytes / 512)) $(((mib + slot_bytes) / 512)) $((slot_bytes / 512)) \
    $((esp_start / 512)) $((esp_bytes / 512)) |
    sfdisk --quiet --wipe never --wipe-partitions never "$disk" >/dev/null ||
    die "sfdisk could not partition $disk"
  local tmp
  tmp=$(mktemp -d)
  mkfs.vfat -C -n ARCSYM-EFI "$tmp/esp" $((esp_bytes / 1024)) >/dev/null || die "mkfs.vfat failed"
  if ! MTOOLS_SKIP_CHECK=1 mmd -i "$tmp/esp" ::/EFI ::/EFI/BOOT ||
    ! MTOOLS_SKIP_CHECK=1 mcopy -i "$tmp/esp" "$efi" ::/EFI/BOOT/BOOTX64.EFI; then
    die "mtools could not write the ESP"
  fi
  local -a vars
  mapfile -t vars < <(boot_bootctl --disk "$disk" grubenv)
  grub-editenv "$tmp/grubenv" create &&
    grub-editenv "$tmp/grubenv" set "${vars[@]}" A_TRY=0 B_TRY=0 || die "grub-editenv failed"
  MTOOLS_SKIP_CHECK=1 mcopy -i "$tmp/esp" "$tmp/grubenv" ::/grubenv || die "mtools could not write grubenv"
  dd if="$tmp/esp" of="$disk" bs=1M seek=$((esp_start / mib)) conv=notrunc,sparse status=none
  rm -rf "$tmp"
}

# The GRUB environment of DISK $1, as `grub-editenv list` prints it.
boot_env_list() {
  local disk=$1 tmp off
  off=$(boot_esp_offset "$disk")
  tmp=$(mktemp)
  MTOOLS_SKIP_CHECK=1 mcopy -n -i "$disk@@$off" ::/grubenv "$tmp" || die "$disk: cannot read grubenv"
  grub-editenv "$tmp" list
  rm -f "$tmp"
}

# Set NAME=VALUE $2... in the GRUB environment of DISK $1 (read, edit, write back, synced).
boot_env_set() {
  local disk=$1 tmp off
  shift
  off=$(boot_esp_offset "$disk")
  tmp=$(mktemp)
  MTOOLS_SKIP_CHECK=1 mcopy -n -i "$disk@@$off" ::/grubenv "$tmp" || die "$disk: cannot read grubenv"
  grub-editenv "$tmp" set "$@" || die "$disk: grub-editenv set $* failed"
  MTOOLS_SKIP_CHECK=1 mcopy -o -i "$disk@@$off" "$tmp" ::/grubenv || die "$disk: cannot write grubenv"
  rm -f "$tmp"
  sync "$disk"
}

# Bring DISK $1's GRUB environment in step with its record, plus NAME=VALUE $2...
boot_env_sync() {
  local disk=$1
  shift
  local -a vars
  mapfile -t vars < <(boot_bootctl --disk "$disk" grubenv)
  [ ${#vars[@]} -gt 0 ] || die "$disk: arcsym-bootctl cannot read the record"
  boot_env_set "$disk" "${vars[@]}" "$@"
}

# The host's build of arcsym-bootctl (the same program the target runs), built if missing.
boot_bootctl() {
  local exe="$ARCSYM_ROOT/build/release/tools/fwupdate/arcsym-bootctl"
  [ -x "$exe" ] || cmake --build "$ARCSYM_ROOT/build/release" --target arcsym-bootctl >&2 ||
    die "arcsym-bootctl did not build"
  "$exe" "$@"
}
