# help: boot the target from its disk as a boot loader would: A/B choice, boot counting, fallback
# shellcheck shell=bash
#
# The runner plays the boot loader (U-Boot with bootcount, or GRUB with grubenv): before each
# boot it reads the disk's boot-selection record, decrements the try counter of a slot on trial
# (or gives the slot up when it has none left), verifies the chosen slot's bundle against the
# disk's keyring and boots its kernel and root file system with the disk attached. The target's
# init runs the health check and marks the slot good, or bad and reboots; a boot that crashes or
# hangs past --boot-timeout counts as failed (a watchdog reset). The loop ends at the first
# healthy boot, which runs CMD (default: print the release and the record), or after --boots.

# shellcheck source=tools/target/fwupdate.sh
source "$ARCSYM_ROOT/tools/target/fwupdate.sh"

# The boot chain of the disk itself: one qemu through every reboot GRUB, a panic or the watchdog
# makes, until CMD ends after a healthy boot or the time for $boots boots is up. Uses the
# caller's disk, boots, boot_timeout, cpus, pass and cmd.
target_boot_firmware() {
  local report rc=0
  report=$(mktemp)
  ARCSYM_TARGET_RUN_REPORT="$report" cmd_target_run --firmware --disk "$disk" \
    --timeout $((boots * boot_timeout)) --cpus "$cpus" "${pass[@]}" -- "${cmd[@]}" || rc=$?
  if grep -q '^health ok' "$report" || { grep -q '^health failed' "$report" && grep -q '^exit ' "$report"; }; then
    rm -f "$report"
    return "$rc"
  fi
  rm -f "$report"
  log "target-boot: no healthy boot within $((boots * boot_timeout)) s"
  "$(fw_tool)" status --disk "$disk" >&2 || true
  return 1
}

target_boot_usage() {
  cat <<'EOF'
usage: tools/arcsym target-boot --disk DISK [options] [-- CMD [ARGS...]]
  --disk DISK         the target disk (tools/arcsym target-disk, tools/arcsym deploy)
  --firmware          boot as the machine does: qemu gets OVMF and the disk only, GRUB on the
                      disk makes the A/B choice and counts the tries, the guest's watchdog
                      resets a hung boot (without it, this runner plays the boot loader)
  --boots N           boots to attempt before giving up (default 5)
  --boot-timeout S    seconds per boot, health check and CMD included (default 180)
  --cpus N            virtual CPUs (default 2: the drive emulator has its own)
  other target-run options (--fwd, --share, --file, -v, --log) pass through
Exit status: CMD's, after a healthy boot; 1 when no boot was healthy.
EOF
}

cmd_target_boot() {
  local disk="" boots=5 boot_timeout=180 cpus=2 firmware=0
  local -a pass=()
  while [ $# -gt 0 ]; do
    case "$1" in
      --disk) disk=${2:?--disk needs a file}; shift ;;
      --boots) boots=${2:?--boots needs a number}; shift ;;
      --boot-timeout) boot_timeout=${2:?--boot-timeout needs seconds}; shift ;;
      --cpus) cpus=${2:?--cpus needs a number}; shift ;;
      --firmware) firmware=1 ;;
      --fwd|--share|--file|--log|--memory|--cwd) pass+=("$1" "${2:?$1 needs an argument}"); shift ;;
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
  local -a cmd=("$@")
  [ ${#cmd[@]} -gt 0 ] || cmd=(sh -c 'cat /etc/arcsym/release; arcsym-bootctl status')

  [ "$firmware" = 0 ] || { target_boot_firmware; return; }

  local fw out n
  fw=$(fw_tool)
  out=$(target_out_dir)
  mkdir -p "$out/runs"
  local loader
  loader=$(mktemp -d "$out/runs/run.boot.XXXXXX")
  # shellcheck disable=SC2064 # expand $loader now
  trap "rm -rf '$loader'" EXIT
  for ((n = 1; n <= boots; n++)); do
    rm -f "$loader/kernel" "$loader/rootfs" "$loader/report"
    local choice rc=0
    choice=$("$fw" boot --disk "$disk" --extract "$loader") ||
      die "target-boot: the boot loader found nothing to boot on $disk"
    log "target-boot: boot $n of $boots: $choice"
    local slot=${choice#slot }
    slot=${slot%% *}
    ARCSYM_TARGET_RUN_REPORT="$loader/report" cmd_target_run --kernel "$loader/kernel" \
      --image "$loader/rootfs" --disk "$disk" --kernel-args "arcsym.slot=$slot" \
      --timeout "$boot_timeout" --cpus "$cpus" "${pass[@]}" -- "${cmd[@]}" || rc=$?
    # shellcheck disable=SC2064 # target-run cleared the EXIT trap
    trap "rm -rf '$loader'" EXIT
    if grep -q '^health ok' "$loader/report" 2>/dev/null; then
      return "$rc"
    fi
    if grep -q '^health failed' "$loader/report" 2>/dev/null && ! grep -q '^reboot ' "$loader/report"; then
      log "target-boot: the good slot itself fails its health check; it keeps running, marked"
      return "$rc"
    fi
    if grep -q '^reboot ' "$loader/report" 2>/dev/null; then
      log "target-boot: slot $slot failed its health check; the target rebooted"
    else
      log "target-boot: slot $slot did not come up (crash, panic or no health verdict within $boot_timeout s): counted as a failed boot"
    fi
  done
  log "target-boot: no healthy boot in $boots attempts"
  "$fw" status --disk "$disk" >&2 || true
  return 1
}
