# help: boot the Linux target under qemu and run a command in it: target-run [opts] -- CMD [ARGS]
# shellcheck shell=bash
#
# The target boots build/target/{kernel,initramfs.cpio.gz} (rebuilt first if an input changed),
# brings up lo, eth0 and vcan0, runs CMD and powers off; target-run exits with CMD's status.
# CMD's argv reaches the target byte for byte: it is written, quoted, into a small cpio that is
# prepended to the image for this run only (nothing goes through the kernel command line).
# The console is saved whole to build/target/logs/; CMD's own output is printed live.

# shellcheck source=tools/target/console.sh
source "$ARCSYM_ROOT/tools/target/console.sh"
# shellcheck source=tools/target/bootloader.sh
source "$ARCSYM_ROOT/tools/target/bootloader.sh"

target_run_usage() {
  cat <<'EOF'
usage: tools/arcsym target-run [options] -- CMD [ARGS...]

  --timeout S          kill the target after S seconds, boot included (default 120); exit 124
  --fwd HOSTPORT:GUESTPORT
                       forward TCP 127.0.0.1:HOSTPORT on the host to GUESTPORT in the target
                       (repeatable; the target is 10.0.2.15, its gateway 10.0.2.2)
  --share DIR          mount host directory DIR read-write at /share in the target (virtio-9p);
                       CMD sees it as $ARCSYM_SHARE. This is how files get out of the target.
  --file HOSTPATH[:GUESTPATH]
                       copy a host file or directory into the target for this run (default
                       /files/<name>); for scripts, configuration, paths (repeatable)
  --cwd DIR            directory CMD starts in, inside the target (default /tmp, or /share)
  --cpus N             virtual CPUs (default 1: under TCG a second one adds ~0.8 s of boot)
  --kernel-args ARGS   extra kernel command line (e.g. 'loglevel=7' with -v to debug bring-up)
  --memory SIZE        guest memory (default 512M)
  --kernel FILE        boot this kernel instead of build/target/kernel
  --image FILE         boot this root file system (initramfs) instead of the build's; with
                       --kernel, the build's image is not made (the boot loader gave both)
  --disk FILE          attach FILE as the target's virtio disk /dev/vda (raw)
  --disk-write-bps N   writes to the disk at most N bytes/s (qemu's throttling): a slow
                       eMMC, so that a test can cut the power in the middle of a write
  --firmware           boot the disk as a machine would: OVMF, then GRUB from the disk's EFI
                       system partition, which chooses the slot (needs --disk; no --kernel or
                       --image). The i6300esb watchdog is attached; a reboot, a panic or a
                       watchdog reset boots the disk again within the same --timeout.
  -v, --verbose        print the whole console (kernel, init) live on stderr
  --log FILE           also copy the console log to FILE

Exit status: CMD's; 124 on timeout; 125 when the target failed to bring itself up; 75 when it
rebooted before CMD (booted without --firmware, a reboot ends qemu).

CMD runs under busybox sh inside the target with stdin from /dev/null; for shell syntax pass
  -- sh -c 'candump -L vcan0 > /share/bus.log & ...'
EOF
}

# Quote each argument for a POSIX shell: 'it'\''s' style, which busybox sh reads back exactly.
target_shell_quote() {
  local a out=""
  for a in "$@"; do
    out+="'${a//\'/\'\\\'\'}' "
  done
  printf '%s\n' "${out% }"
}

cmd_target_run() {
  local timeout=120 share="" cwd="" cpus=1 kargs="" memory=512M verbose=0 copy_log=""
  local kernel_file="" image_file="" disk_file="" firmware=0 disk_bps=""
  local -a fwds=() files=()
  while [ $# -gt 0 ]; do
    case "$1" in
      --timeout) timeout=${2:?--timeout needs seconds}; shift ;;
      --fwd) fwds+=("${2:?--fwd needs HOSTPORT:GUESTPORT}"); shift ;;
      --share) share=${2:?--share needs a directory}; shift ;;
      --file) files+=("${2:?--file needs HOSTPATH[:GUESTPATH]}"); shift ;;
      --cwd) cwd=${2:?--cwd needs a directory}; shift ;;
      --cpus) cpus=${2:?--cpus needs a number}; shift ;;
      --kernel-args) kargs=${2?--kernel-args needs an argument}; shift ;;
      --memory) memory=${2:?--memory needs a size}; shift ;;
      --log) copy_log=${2:?--log needs a file}; shift ;;
      --kernel) kernel_file=${2:?--kernel needs a file}; shift ;;
      --image) image_file=${2:?--image needs a file}; shift ;;
      --disk) disk_file=${2:?--disk needs a file}; shift ;;
      --disk-write-bps) disk_bps=${2:?--disk-write-bps needs bytes per second}; shift
        [[ $disk_bps =~ ^[1-9][0-9]{3,11}$ ]] || die "target-run: --disk-write-bps wants 1000 or more bytes/s, not '$disk_bps'" ;;
      --firmware) firmware=1 ;;
      -v|--verbose) verbose=1 ;;
      -h|--help) target_run_usage; return 0 ;;
      --) shift; break ;;
      *) die "target-run: unknown option '$1' (the command goes after --; see target-run --help)" ;;
    esac
    shift
  done
  [ $# -gt 0 ] || die "target-run: no command given (tools/arcsym target-run [options] -- CMD [ARGS...])"
  [[ $timeout =~ ^[1-9][0-9]*$ ]] || die "target-run: --timeout wants whole seconds > 0, not '$timeout'"
  [[ $cpus =~ ^[1-8]$ ]] || die "target-run: --cpus wants 1..8, not '$cpus'"

  # Host forwards: always bound to 127.0.0.1, never to other interfaces.
  local netdev="user,id=n0,restrict=on" f
  for f in "${fwds[@]}"; do
    [[ $f =~ ^([0-9]{1,5}):([0-9]{1,5})$ ]] || die "target-run: --fwd wants HOSTPORT:GUESTPORT, not '$f'"
    netdev+=",hostfwd=tcp:127.0.0.1:${BASH_REMATCH[1]}-:${BASH_REMATCH[2]}"
  done

  local f2
  for f2 in "$kernel_file" "$image_file" "$disk_file"; do
    [ -z "$f2" ] || [ -f "$f2" ] || die "target-run: $f2: no such file"
  done
  if [ "$firmware" = 1 ]; then
    [ -n "$disk_file" ] || die "target-run: --firmware boots a disk: give --disk FILE"
    [ -z "$kernel_file$image_file$kargs" ] ||
      die "target-run: --firmware takes kernel, rootfs and command line from the disk's boot loader, not --kernel/--image/--kernel-args"
    boot_need_tools
  elif [ -z "$kernel_file" ] || [ -z "$image_file" ]; then
    cmd_target_image
  fi
  local out
  out=$(target_out_dir)
  mkdir -p "$out"
  [ -n "$kernel_file" ] || kernel_file="$out/kernel"
  [ -n "$image_file" ] || image_file="$out/initramfs.cpio.gz"

  local run
  mkdir -p "$out/runs" "$out/logs"
  # Runs killed with SIGKILL leave their directory behind; clear those older than two hours.
  find "$out/runs" -mindepth 1 -maxdepth 1 -name 'run.*' -mmin +120 -exec rm -rf {} + 2>/dev/null || true
  run=$(mktemp -d "$out/runs/run.XXXXXX")
  # shellcheck disable=SC2064 # expand $run now: it is local to this function
  trap "rm -rf '$run'" EXIT

  # The per-run part of the image: the command, and what init needs to know about this run.
  local token
  token=$(od -An -N8 -tx1 /dev/urandom | tr -d ' \n')
  mkdir -p "$run/root/etc/arcsym"
  local spec src dst
  for spec in "${files[@]}"; do
    src=${spec%%:*}
    dst=${spec#"$src"}
    dst=${dst#:}
    [ -n "$dst" ] || dst="/files/$(basename "$src")"
    [ -e "$src" ] || die "target-run: --file $src: no such file or directory"
    case "$dst" in
      /tmp|/tmp/*|/proc*|/sys*|/dev*|/share|/share/*|/etc/arcsym*|/init)
        die "target-run: --file destination $dst is hidden or owned by the target's init; use e.g. /files/..." ;;
      /*) ;;
      *) die "target-run: --file destination must be absolute, not '$dst'" ;;
    esac
    mkdir -p "$run/root$(dirname "$dst")"
    cp -RL "$src" "$run/root$dst"
  done
  target_shell_quote "$@" >"$run/root/etc/arcsym/run"
  {
    echo "TOKEN=$token"
    echo "SHARE=$([ -n "$share" ] && echo 1 || echo 0)"
    [ -z "$cwd" ] || echo "WORKDIR=$(target_shell_quote "$cwd")"
    [ -n "$cwd" ] || [ -z "$share" ] || echo "WORKDIR=/share"
  } >"$run/root/etc/arcsym/run.env"
  (cd "$run/root" && find . | LC_ALL=C sort | cpio --create --format=newc --owner=0:0 --quiet) >"$run/run.cpio"

  # shellcheck disable=SC2054 # the commas are qemu's option syntax
  local -a qemu=(qemu-system-x86_64 -nodefaults -no-user-config -machine q35 -accel tcg
    -smp "$cpus" -m "$memory" -display none -monitor none -serial stdio
    -netdev "$netdev" -device e1000,netdev=n0,romfile=)
  if [ "$firmware" = 1 ]; then
    # The firmware's variables are per run (the machine's NVRAM); its code is Debian's, read-only.
    # The run's files reach init by fw_cfg: nothing of this run is written to the disk.
    cp "$BOOT_OVMF_VARS" "$run/ovmf-vars.fd"
    local runpath
    runpath=$(realpath "$run")
    qemu+=(-drive "if=pflash,format=raw,unit=0,readonly=on,file=${BOOT_OVMF_CODE//,/,,}"
      -drive "if=pflash,format=raw,unit=1,file=${runpath//,/,,}/ovmf-vars.fd"
      -fw_cfg "name=opt/arcsym/run.cpio,file=${runpath//,/,,}/run.cpio"
      -device i6300esb -action watchdog=reset)
  else
    # An uncompressed archive must come first: the kernel cannot find one after a gzip stream.
    cat "$run/run.cpio" "$image_file" >"$run/initrd"
    qemu+=(-no-reboot -kernel "$kernel_file" -initrd "$run/initrd"
      -append "console=ttyS0 quiet loglevel=3 panic=-1 8250.nr_uarts=1${kargs:+ $kargs}")
  fi
  if [ -n "$disk_file" ]; then
    local diskpath
    diskpath=$(realpath "$disk_file")
    # cache=writethrough: what the target syncs is in the file when it says so.
    qemu+=(-drive "file=${diskpath//,/,,},format=raw,if=virtio,cache=writethrough${disk_bps:+,throttling.bps-write=$disk_bps}")
  fi
  if [ -n "$share" ]; then
    mkdir -p "$share"
    local sharepath
    sharepath=$(realpath "$share")
    # qemu's option syntax escapes a comma by doubling it.
    qemu+=(-virtfs "local,path=${sharepath//,/,,},mount_tag=share,security_model=none,id=share")
  fi

  local log
  log="$out/logs/$(date -u +%Y%m%dT%H%M%SZ)-$$.log"
  ln -sfn "$(basename "$log")" "$out/logs/latest.log"
  target_prune_logs "$out/logs" 50

  # qemu runs in the background so that the INT/TERM trap can act at once (bash defers traps
  # while a foreground pipeline runs): Ctrl-C or a harness's kill stops qemu, never orphans it.
  local t0 qemu_status interrupted=0 pipe
  t0=$(target_now_us)
  (
    # qemu's own complaints (a busy forward port, say) go to a file, not into CMD's output.
    timeout --kill-after=5 "$timeout" "${qemu[@]}" </dev/null 2>"$run/qemu.err" &
    echo $! >"$run/timeout.pid"
    status=0
    wait $! || status=$?
    echo "$status" >"$run/qemu.status"
  ) | target_console_reader "$token" "$log" "$run" "$t0" "$verbose" &
  pipe=$!
  trap 'interrupted=1; kill -TERM "$(cat "$run/timeout.pid" 2>/dev/null)" 2>/dev/null || true' INT TERM
  while kill -0 "$pipe" 2>/dev/null; do
    wait "$pipe" || true
  done
  trap - INT TERM
  qemu_status=$(cat "$run/qemu.status" 2>/dev/null || echo 125)
  if [ -s "$run/qemu.err" ]; then
    { echo "--- qemu stderr"; cat "$run/qemu.err"; } >>"$log"
    # A kill on timeout makes qemu say so; anything else qemu says is worth showing.
    grep -v 'terminating on signal' "$run/qemu.err" >&2 || true
  fi
  [ -z "$copy_log" ] || cp "$log" "$copy_log"

  # For a caller that boots in a loop (target-boot): what this boot said about itself.
  if [ -n "${ARCSYM_TARGET_RUN_REPORT:-}" ]; then
    local k
    : >"$ARCSYM_TARGET_RUN_REPORT"
    for k in slot health reboot boot exit init-error grub; do
      [ -f "$run/$k" ] && printf '%s %s\n' "$k" "$(cat "$run/$k")" >>"$ARCSYM_TARGET_RUN_REPORT"
    done
    printf 'log %s\n' "$log" >>"$ARCSYM_TARGET_RUN_REPORT"
  fi
  if [ "$interrupted" = 1 ]; then
    log "target-run: interrupted; qemu stopped (console log: $log)"
    return 130
  fi
  local verdict=0
  target_run_verdict "$run" "$log" "$qemu_status" "$timeout" || verdict=$?
  # Callers that boot more than once (target-boot) must not pile up run directories.
  rm -rf "$run"
  trap - EXIT
  return "$verdict"
}
