# help: show a target disk's boot record and GRUB's A/B state: slots, versions, tries, reasons
# shellcheck shell=bash
# shellcheck source=tools/target/fwupdate.sh
source "$ARCSYM_ROOT/tools/target/fwupdate.sh"
# shellcheck source=tools/target/bootloader.sh
source "$ARCSYM_ROOT/tools/target/bootloader.sh"

cmd_disk_status() {
  case "${1:-}" in
    ""|-h|--help) echo "usage: tools/arcsym disk-status DISK [--raw]"; [ -n "${1:-}" ]; return ;;
  esac
  "$(fw_tool)" status --disk "$1" "${@:2}" || return
  # --raw is the record alone, for scripts; the summary adds what GRUB will do next.
  if [ "${2:-}" != --raw ] && boot_disk_has_loader "$1"; then
    printf '  GRUB environment (what the boot loader reads):'
    boot_env_list "$1" | grep -E '^(ORDER|[AB]_OK|[AB]_TRY|MAX_TRY)=' | tr '\n' ' ' | sed 's/ $//; s/^/ /'
    echo
  fi
}
