# help: write a signed bundle to a target disk's inactive slot and switch to it (deploy --help)
# shellcheck shell=bash
# shellcheck source=tools/target/fwupdate.sh
source "$ARCSYM_ROOT/tools/target/fwupdate.sh"
# shellcheck source=tools/target/bootloader.sh
source "$ARCSYM_ROOT/tools/target/bootloader.sh"

deploy_usage() {
  cat <<'EOF'
usage: tools/arcsym deploy BUNDLE --disk DISK [--force] [--tries N] [--progress auto|bar|lines|none]
       tools/arcsym deploy BUNDLE --to ADDRESS:PORT [--force] [--tries N] [--progress ...]

Checks everything before writing anything: the signature against the key the disk was made
with, every part's SHA-256, the target, the version (no downgrade without --force) and the
size. Then marks the inactive slot as being written, writes it (synced chunk by chunk, with a
progress bar on a terminal), reads it back past the page cache and verifies it as the booted
system will, and only then switches the record, and GRUB's environment block on the disk, to
try the new slot for N boots (default 3). The new slot becomes the good one when its health
check passes on the target (tools/arcsym target-boot); otherwise GRUB returns to the good slot.
With --to, the target is running: `arcsym-bootctl serve-install` in it (reached through a
qemu forward, e.g. tools/arcsym target-boot --disk DISK --fwd 5556:5556 -- arcsym-bootctl
serve-install) receives the bundle, after the host checked it against the target's own record
and keyring; the target writes its inactive slot, reads it back and puts it on trial for its
next boot.
Exit status: 0 written, 2 usage, 3 refused (nothing written), 4 I/O failure.
EOF
}

cmd_deploy() {
  local bundle="" disk="" to=""
  local -a args=()
  while [ $# -gt 0 ]; do
    case "$1" in
      --disk) disk=${2:?--disk needs a file}; shift ;;
      --to) to=${2:?--to needs ADDRESS:PORT}; shift ;;
      --force) args+=(--force) ;;
      --tries) args+=(--tries "${2:?--tries needs a number}"); shift ;;
      --progress) args+=(--progress "${2:?--progress needs auto|bar|lines|none}"); shift ;;
      -h|--help) deploy_usage; return 0 ;;
      -*) die "deploy: unknown option '$1' (see deploy --help)" ;;
      *) [ -z "$bundle" ] || die "deploy: one bundle at a time ('$bundle' and '$1')"; bundle=$1 ;;
    esac
    shift
  done
  [ -n "$bundle" ] && { [ -n "$disk" ] || [ -n "$to" ]; } ||
    die "deploy: usage: tools/arcsym deploy BUNDLE --disk DISK | --to ADDRESS:PORT"
  [ -z "$disk" ] || [ -z "$to" ] || die "deploy: --disk or --to, not both"
  if [ -n "$disk" ]; then args=(--disk "$disk" "${args[@]}"); else args=(--to "$to" "${args[@]}"); fi
  local rc=0
  if [ -z "$disk" ] || ! boot_disk_has_loader "$disk"; then
    "$(fw_tool)" deploy "$bundle" "${args[@]}" || rc=$?
    return "$rc"
  fi
  # GRUB must never boot the slot while it is written: a slot still waiting for its trial is
  # taken off GRUB's list first (an empty or given-up slot is off it already, and the disk
  # stays byte for byte as it was when the deploy refuses the bundle).
  local slot taken=0
  slot=$(boot_inactive_slot "$disk")
  if boot_env_list "$disk" | grep -qx "${slot}_OK=1"; then
    boot_env_set "$disk" "${slot}_OK=0"
    taken=1
  fi
  "$(fw_tool)" deploy "$bundle" "${args[@]}" || rc=$?
  if [ "$rc" = 0 ]; then
    boot_env_sync "$disk" "${slot}_TRY=0"
  elif [ "$taken" = 1 ]; then
    boot_env_sync "$disk"
  fi
  return "$rc"
}
