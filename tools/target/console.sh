# Sourced by tools/arcsym.d/target-run.sh: reading the target's serial console.
# shellcheck shell=bash
#
# The console carries kernel messages, init's bring-up and CMD's output, framed by the markers
# that firmware/target/init prints (see there). The reader saves every line to the log, prints
# CMD's lines live on stdout, and leaves what it learned as files in the run directory:
#   boot        seconds from qemu start to CMD start, and the guest's uptime then
#   exit        CMD's exit status
#   init-error  what bring-up step failed
#   slot        slot and version, when booted from a target disk's slot
#   health      the post-update health check's verdict ("ok ..." or "failed <reason>")
#   reboot      why the target rebooted (instead of running the command)

# Microseconds since the epoch (EPOCHREALTIME's decimal point follows the locale).
target_now_us() {
  local t=${EPOCHREALTIME//[.,]/}
  printf '%s\n' "$((10#$t))"
}

# Read the console on stdin. $1 token, $2 log file, $3 run dir, $4 start time (us), $5 verbose.
target_console_reader() {
  local token=$1 log=$2 run=$3 t0=$4 verbose=$5
  local state=boot line rest us
  exec {logfd}>"$log"
  while IFS= read -r line || [ -n "$line" ]; do
    line=${line%$'\r'}
    printf '%s\n' "$line" >&"$logfd"
    case $line in
      *"ARCSYM:$token:start uptime="*)
        us=$(($(target_now_us) - t0))
        rest=${line##*uptime=}
        printf '%d.%02d %s\n' $((us / 1000000)) $((us % 1000000 / 10000)) "$rest" >"$run/boot"
        log "target-run: target up in $(cut -d' ' -f1 "$run/boot") s (qemu start to CMD start; guest uptime $rest s)"
        state=cmd
        ;;
      *"ARCSYM:$token:exit="*)
        # CMD's last line may lack its newline; then the marker shares the line with it.
        rest=${line%%ARCSYM:"$token":exit=*}
        [ -z "$rest" ] || printf '%s\n' "$rest"
        printf '%s\n' "${line##*exit=}" >"$run/exit"
        state=finished
        ;;
      *"ARCSYM:$token:slot="*)
        printf '%s\n' "${line##*slot=}" >"$run/slot"
        log "target-run: booted slot ${line##*slot=}"
        ;;
      *"ARCSYM:$token:health="*)
        printf '%s\n' "${line##*health=}" >"$run/health"
        log "target-run: health check: ${line##*health=}"
        ;;
      *"ARCSYM:$token:reboot="*)
        printf '%s\n' "${line##*reboot=}" >"$run/reboot"
        log "target-run: target reboots: ${line##*reboot=}"
        state=finished
        ;;
      *"arcsym-grub: "*)
        # The boot loader's choice (firmware/target/grub.cfg), behind the firmware's escapes.
        printf '%s\n' "${line##*arcsym-grub: }" >>"$run/grub"
        log "target-run: GRUB: ${line##*arcsym-grub: }"
        ;;
      *"ARCSYM:$token:init-error="*)
        printf '%s\n' "${line##*init-error=}" >"$run/init-error"
        state=finished
        ;;
      *)
        if [ "$state" = cmd ]; then
          printf '%s\n' "$line"
        elif [ "$verbose" = 1 ]; then
          printf '%s\n' "$line" >&2
        fi
        ;;
    esac
  done
  exec {logfd}>&-
}

# Decide target-run's exit status from what the reader found. $1 run dir, $2 log,
# $3 exit status of timeout(1)+qemu, $4 the timeout in seconds.
target_run_verdict() {
  local run=$1 log=$2 qemu_status=$3 timeout=$4
  if [ -f "$run/exit" ]; then
    local code
    code=$(cat "$run/exit")
    [ "$code" = 0 ] || log "target-run: command exited with status $code (console log: $log)"
    return "$code"
  fi
  if [ -f "$run/reboot" ]; then
    log "target-run: the target rebooted before the command ran: $(cat "$run/reboot") (console log: $log)"
    return 75
  fi
  if [ -f "$run/init-error" ]; then
    log "target-run: target bring-up failed: $(cat "$run/init-error") (console log: $log); last console lines:"
    tail -n 15 "$log" >&2
    return 125
  fi
  if [ "$qemu_status" = 124 ] || [ "$qemu_status" = 137 ]; then
    if [ -f "$run/boot" ]; then
      log "target-run: timed out after $timeout s: the command was still running; qemu killed (console log: $log)"
    else
      log "target-run: timed out after $timeout s before the target finished booting; qemu killed (console log: $log)"
      tail -n 15 "$log" >&2
    fi
    return 124
  fi
  log "target-run: the target stopped without reporting the command's exit status (qemu exit $qemu_status; console log: $log); last console lines:"
  tail -n 15 "$log" >&2
  return 125
}

# Keep only the newest $2 console logs in directory $1.
target_prune_logs() {
  local dir=$1 keep=$2
  find "$dir" -maxdepth 1 -type f -name '*.log' -printf '%T@ %p\n' | sort -rn |
    tail -n +"$((keep + 1))" | cut -d' ' -f2- | xargs -r rm -f
}
