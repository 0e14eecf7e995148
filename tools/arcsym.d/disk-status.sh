# help: show a target disk's boot record: slots, versions, tries, why a slot was given up
# shellcheck shell=bash
# shellcheck source=tools/target/fwupdate.sh
source "$ARCSYM_ROOT/tools/target/fwupdate.sh"

cmd_disk_status() {
  case "${1:-}" in
    ""|-h|--help) echo "usage: tools/arcsym disk-status DISK [--raw]"; [ -n "${1:-}" ]; return ;;
  esac
  "$(fw_tool)" status --disk "$1" "${@:2}"
}
