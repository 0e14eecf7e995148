# help: boot the target from its disk as the machine does: firmware, GRUB's A/B choice, watchdog
# shellcheck shell=bash
#
# qemu gets the firmware (OVMF) and the disk, nothing else: GRUB on the disk's EFI system
# partition chooses the slot from its environment block, counts the try and boots the slot's
# kernel and rootfs (firmware/target/grub.cfg). The target's init arms its watchdog, runs the
# health check and marks the slot good, or bad and reboots; a panic reboots, a hang is reset by
# the watchdog, and GRUB gives a slot up when its tries are spent. One qemu runs through every
# reboot until CMD (default: print the release and the record) ends after a healthy boot, or
# the time for --boots boots is up.

# shellcheck source=tools/target/fwupdate.sh
source "$ARCSYM_ROOT/tools/target/fwupdate.sh"

target_boot_usage() {
  cat <<'EOF2'
usage: tools/arcsym target-boot --disk DISK [options] [-- CMD [ARGS...]]
  --disk DISK         the target disk (tools/arcsym target-disk, tools/arcsym deploy)
  --boots N           boots to allow time for (default 5)
  --boot-timeout S    seconds per boot, health check and CMD included (default 180); the
                      whole run may take N * S
  --cpus N            virtual CPUs (default 2: the drive emulator has its own)
  other target-run options (--fwd, --share, --file, --disk-write-bps, -v, --log) pass through
Exit status: CMD's, after a healthy boot; 1 when no boot was healthy in time.
EOF2
}

cmd_target_boot() {
  local disk="" boots=5 boot_timeout=180 cpus=2
  local -a pass=()
  while [ $# -gt 0 ]; do
    case "$1" in
      --disk) disk=${2:?--disk needs a file}; shift ;;
      --boots) boots=${2:?--boots needs a number}; shift ;;
      --boot-timeout) boot_timeout=${2:?--boot-timeout needs seconds}; shift ;;
      --cpus) cpus=${2:?--cpus needs a number}; shift ;;
      --fwd|--share|--file|--log|--memory|--cwd|--disk-write-bps) pass+=("$1" "${2:?$1 needs an argument}"); shift ;;
      -v|--verbose) pass+=("$1") ;;
      -h|--help) target_boot_usage; return 0 ;;
      --) shift; break ;;
      *) die "target-boot: unknown option '$1' (see target-boot --help)" ;;
    esac
    shift
  done
  [ -n "$disk" ] || die "target-boot: --disk DISK is required"
  [ -f "$disk" ] || die "target-boot: $disk: no such file"
  [[ $boots =~ ^[1-9][0-9]?$ ]] || die "target-boot: --boots wants 1..99, not '$boots'"
  [[ $boot_timeout =~ ^[1-9][0-9]*$ ]] || die "target-boot: --boot-timeout wants whole seconds, not '$boot_timeout'"
  local -a cmd=("$@")
  [ ${#cmd[@]} -gt 0 ] || cmd=(sh -c 'cat /etc/arcsym/release; arcsym-bootctl status')

  local report rc=0
  report=$(mktemp)
  ARCSYM_TARGET_RUN_REPORT="$report" cmd_target_run --firmware --disk "$disk" \
    --timeout $((boots * boot_timeout)) --cpus "$cpus" "${pass[@]}" -- "${cmd[@]}" || rc=$?
  # Healthy, or the good slot failing its own check (it keeps running: nothing better to boot).
  if grep -q '^exit ' "$report" && grep -q '^health ' "$report"; then
    rm -f "$report"
    return "$rc"
  fi
  rm -f "$report"
  log "target-boot: no healthy boot within $((boots * boot_timeout)) s"
  "$(fw_tool)" status --disk "$disk" >&2 || true
  return 1
}
