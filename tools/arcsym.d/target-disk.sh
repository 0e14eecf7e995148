# help: make a target disk: boot record, keyring, slots A and B, a first bundle in A (target-disk --help)
# shellcheck shell=bash
# shellcheck source=tools/target/fwupdate.sh
source "$ARCSYM_ROOT/tools/target/fwupdate.sh"
# shellcheck source=tools/target/bootloader.sh
source "$ARCSYM_ROOT/tools/target/bootloader.sh"

target_disk_usage() {
  cat <<EOF
usage: tools/arcsym target-disk --out DISK [--bundle BUNDLE] [options]
  --out DISK      the disk image file to make (raw; qemu attaches it as /dev/vda)
  --bundle FILE   first release, written to slot A and marked good (factory provisioning)
  --pubkey FILE   the key every bundle must be signed with (default $(fw_key_prefix).pub)
  --slot-mib N    size of each slot (default 64)
  --force         replace an existing DISK
The disk (GPT): slots A and B, then the EFI system partition with GRUB and its environment
block; the boot-selection record and the keyring sit between the GPT and slot A
(tools/fwupdate/include/arcsym/fwupdate/disk_layout.hpp, tools/target/bootloader.sh).
EOF
}

cmd_target_disk() {
  local -a args=()
  local pubkey="" outdisk="" slot_mib=64
  while [ $# -gt 0 ]; do
    case "$1" in
      --out) outdisk=${2:?--out needs a file}; shift ;;
      --bundle) args+=(--bundle "${2:?--bundle needs a file}"); shift ;;
      --pubkey) pubkey=${2:?--pubkey needs a file}; shift ;;
      --slot-mib) slot_mib=${2:?--slot-mib needs a number}; shift ;;
      --force) args+=(--force) ;;
      -h|--help) target_disk_usage; return 0 ;;
      *) die "target-disk: unknown argument '$1' (see target-disk --help)" ;;
    esac
    shift
  done
  [ -n "$outdisk" ] || die "target-disk: --out DISK is required (see target-disk --help)"
  [ -n "$pubkey" ] || pubkey="$(fw_key_prefix).pub"
  [ -f "$pubkey" ] || die "target-disk: no public key at $pubkey (make one: tools/arcsym keygen)"
  [[ $slot_mib =~ ^[1-9][0-9]{0,4}$ ]] || die "target-disk: --slot-mib wants a whole number of MiB, not '$slot_mib'"
  boot_need_tools
  "$(fw_tool)" disk-create --out "$outdisk" --pubkey "$pubkey" --compatible "$FW_COMPATIBLE" \
    --slot-mib "$slot_mib" "${args[@]}"
  boot_disk_add_loader "$outdisk" $((slot_mib * 1024 * 1024))
  log "target-disk: GPT with slots A and B and an EFI system partition (GRUB $(grub-mkstandalone --version | sed 's/.* //'))"
}
