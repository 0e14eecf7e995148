# help: the main job: a pipe-bride weld fed from the host to weldctl on the Linux target
#
# Builds the target image, predicts the run offline (weldpath simulate), boots the target with
# the drive emulator and weldctl on vcan0, streams the path with `weldpath send` through a
# 127.0.0.1 forward, then compares the executed run with the prediction (weldpath compare).
# Defaults: the mean-joint strategy at the placement `weldpath place` found (docs/reproduction.md,
# "Assembly placement"), with its theta_Lambda, both read from the placement.json shipped beside
# the cell (firmware/cells/<cell>.pipe-bride.placement.json), four turns of 14 s each (the paper's 280 s
# time-scaled by 20) and the null-space gain scaled by the same 20 so the self-motion keeps pace
# with the path. Turn 1 carries the robot from its start pose into the weld's repeating motion;
# the summary shows turns 2 and 3 ending where the turn before ended (the paper's point), and
# turn 4 ending with the stop ramp.
# ARCSYM_DEMO_PERIOD, ARCSYM_DEMO_TURNS, ARCSYM_DEMO_STRATEGY (none|mid|mean),
# ARCSYM_DEMO_PLACEMENT (x,y,z,yaw, instead of the placement.json), ARCSYM_DEMO_THETA_BAR and
# ARCSYM_DEMO_K_NULL change the run. ARCSYM_DEMO_CELL runs it on another cell
# (firmware/cells/*.toml or your own): weldctl, the emulated drives and the prediction all read
# it; its placement.json beside it is used when there is one, else give
# ARCSYM_DEMO_PLACEMENT_JSON (a placement.json of `weldpath place --cell ...`) or the numbers.
# ARCSYM_DEMO_PROGRAM=FILE runs a weld program instead (docs/programs.md, e.g.
# docs/examples/welds/two-seams.toml) with the emulated power source on the bus (node 10),
# the mid-joint strategy and weldctl's own placement unless told otherwise; the summary adds the
# arc's timeline as weldctl switched it.
cmd_demo() {
  local t0=$SECONDS
  # Only what the demo runs (the target's programs and weldpath), not the test suite.
  build_target_programs >&2
  cmd_target_image >&2
  # From here the host computes with the libm variants the target gets, so the prediction (and
  # a program's planned samples) are the target's run bit for bit; local to the demo.
  local GLIBC_TUNABLES=${GLIBC_TUNABLES:-}
  # shellcheck source=tools/target/target-libm.sh
  source "$ARCSYM_ROOT/tools/target/target-libm.sh"
  local wp="$ARCSYM_ROOT/build/release/tools/weldpath/weldpath"
  local key="$ARCSYM_ROOT/build/target/intake.key"  # the image's intake key (target-image makes it)
  local out="$ARCSYM_ROOT/build/demo"
  local cell=${ARCSYM_DEMO_CELL:-firmware/cells/puma560-torch.toml}
  local period=${ARCSYM_DEMO_PERIOD:-14}
  local turns=${ARCSYM_DEMO_TURNS:-4}
  local strategy=${ARCSYM_DEMO_STRATEGY:-mean}
  local placement=${ARCSYM_DEMO_PLACEMENT:-}
  local k_null=${ARCSYM_DEMO_K_NULL:-20}
  # A placement.json is read by weldpath itself (config and simulate alike), its theta_Lambda
  # the mean strategy's theta_bar unless ARCSYM_DEMO_THETA_BAR says otherwise.
  local json=${ARCSYM_DEMO_PLACEMENT_JSON:-}
  local program=${ARCSYM_DEMO_PROGRAM:-}
  if [ -n "$program" ]; then
    [ -f "$program" ] || die "demo: $program: no such file"
    program=$(realpath "$program")
    strategy=${ARCSYM_DEMO_STRATEGY:-mid}
    k_null=${ARCSYM_DEMO_K_NULL:-1}
  fi
  [ -n "$json" ] || [ -n "$placement" ] || [ -n "$program" ] || json="${cell%.toml}.pipe-bride.placement.json"
  local -a bar=()
  [ -z "${ARCSYM_DEMO_THETA_BAR:-}" ] || bar=(--theta-bar "$ARCSYM_DEMO_THETA_BAR")
  if [ -n "$json" ]; then
    [ -f "$json" ] || die "demo: $json: no such file (give ARCSYM_DEMO_PLACEMENT_JSON or ARCSYM_DEMO_PLACEMENT for $cell)"
    placement=$(realpath "$json")
  fi
  rm -rf "$out"
  mkdir -p "$out/target" "$out/files"
  # The cell as the target reads it: a URDF cell with its joints written out (the target's
  # programs read no URDF), a DH cell as it is (so the Puma keeps its DH table and its bits).
  "$wp" cell show --cell "$cell" >/dev/null 2>"$out/cell.err" ||
    die "demo: cannot read the cell: $(cat "$out/cell.err")"
  if grep -q '^urdf *=' "$cell"; then
    "$wp" cell resolve --cell "$cell" --out "$out/files/cell.toml" 2>/dev/null
  else
    cp "$cell" "$out/files/cell.toml"
  fi
  # weldctl's configuration for this run: the shipped defaults with the demo's choices, and
  # heartbeat / following-error bounds that tolerate the ~100 ms stalls of a TCG guest. The
  # shipped weldctl.toml supervises the Puma's speeds; another cell is supervised at its drives'
  # ratings. The cell is beside it in /files, so "cell.toml" reads on the host and in the guest.
  local -a speeds=()
  [ "$(basename "$cell")" = puma560-torch.toml ] || speeds=(--unset supervision.max_velocity --unset supervision.max_acceleration)
  local -a where=() arc=()
  [ -z "$placement" ] || where=(--placement "$placement")
  [ -z "$program" ] || arc=(--set power_source.node=10)
  "$wp" config --from "$ARCSYM_ROOT/firmware/config/weldctl.toml" --out "$out/files/weldctl.toml" \
    --cell cell.toml "${where[@]}" --strategy "$strategy" "${bar[@]}" "${arc[@]}" \
    --k-null "$k_null" --unset home.theta "${speeds[@]}" \
    --set server.address='"0.0.0.0"   # inside the target; the host reaches it only via qemu'"'"'s 127.0.0.1 forward' \
    --set server.key_file='"/etc/arcsym/intake.key"   # made with the image: build/target/intake.key' \
    --set bus.heartbeat_ms=50 --set bus.heartbeat_timeout_ms=300 \
    --set supervision.max_following_error_rad=0.1 2>"$out/config.err" ||
    die "demo: weldpath config: $(cat "$out/config.err")"
  cp "$ARCSYM_ROOT/tools/demo/guest.sh" "$out/files/guest.sh"
  [ -z "$program" ] || echo 10 >"$out/files/power-source"
  # What is welded: the pipe-bride's turns, or the program (simulate, send and compare alike).
  local -a path=(--path pipe-bride --period "$period" --ramp-s 1 --turns "$turns")
  [ -z "$program" ] || path=(--path "$program")

  if [ -n "$program" ]; then
    log "demo: offline prediction of $program on $cell (strategy $strategy)"
  else
    log "demo: offline prediction on $cell (strategy $strategy, $turns turns of ${period} s, 1 s ramps)"
  fi
  # --mean-iterations 0: theta-bar as given, the computation weldctl runs; the seed is the
  # cell's home as weldctl reads it from the drives (--seed-from-drives: rounded to encoder
  # counts), where weldctl solves the start from, so the prediction is the run bit for bit.
  "$wp" simulate --cell "$out/files/cell.toml" "${path[@]}" --strategy "$strategy" \
    "${where[@]}" "${bar[@]}" \
    --k-null "$k_null" --mean-iterations 0 --seed-from-drives --out "$out/offline" \
    >"$out/offline.txt" || { cat "$out/offline.txt"; die "demo: the offline prediction failed"; }

  local port i
  # shellcheck source=tools/target/loopback.sh
  source "$ARCSYM_ROOT/tools/target/loopback.sh"
  port=$(loopback_free_port) || die "demo: no free loopback port for the forward"
  log "demo: booting the target (weldctl + six emulated drives on vcan0), path intake on 127.0.0.1:$port"
  "$ARCSYM_ROOT/tools/arcsym" target-run --timeout 400 --cpus 2 --share "$out/target" \
    --file "$out/files/weldctl.toml" --file "$out/files/cell.toml" --file "$out/files/guest.sh" \
    $([ -z "$program" ] || echo "--file $out/files/power-source") \
    --fwd "$port:5555" -- sh /files/guest.sh >"$out/target.log" 2>&1 &
  local target_pid=$!

  for i in $(seq 1 240); do
    "$wp" status --key "$key" --to "127.0.0.1:$port" >/dev/null 2>&1 && break
    kill -0 "$target_pid" 2>/dev/null || break
    sleep 0.5
  done
  local send_rc=0
  local -a sent=("${path[@]}")
  [ -z "$program" ] || sent=("$program")  # send takes a program as its path argument
  "$wp" send --key "$key" --to "127.0.0.1:$port" "${sent[@]}" || send_rc=$?
  local target_rc=0
  wait "$target_pid" || target_rc=$?

  echo
  echo "== target console (weldctl and the drives) =="
  grep -E '^(weldctl|puma-drives)' "$out/target.log" | grep -vE '^weldctl: \[' | tail -12
  grep -E '^weldctl: \[' "$out/target.log" | grep -v ' arc: ' | tail -8
  echo
  local cmp_rc=0
  if [ -s "$out/target/executed.csv" ]; then
    echo "== executed run vs offline prediction =="
    "$wp" compare --cell "$out/files/cell.toml" --predicted "$out/offline/trajectory.csv" \
      --executed "$out/target/executed.csv" --out "$out/compare" >"$out/compare.txt" || cmp_rc=$?
    cat "$out/compare.txt"
  else
    echo "no executed trajectory was recorded"; cmp_rc=1
  fi
  echo
  echo "== summary =="
  echo "  path sent: $([ $send_rc -eq 0 ] && echo completed || echo "FAILED (weldpath send exit $send_rc)")"
  echo "  target: weldctl exit $target_rc"
  grep -E 'max tip error|min limit margin|limits respected' "$out/offline.txt" |
    if [ -n "$program" ]; then sed 's/; no full-speed turn.*//'; else cat; fi | sed 's/^ */  prediction: /'
  # Turn by turn as the robot executed it: the first turn is the start-up, the rest repeat.
  if [ -z "$program" ]; then
    grep -E '^executed: ' "$out/compare.txt" 2>/dev/null | sed 's/^executed: /  executed: /'
  else
    # A program is no repeating turn: what counts is executed = predicted, sample by sample.
    grep -E '^compared ' "$out/compare.txt" 2>/dev/null | sed 's/^/  executed vs predicted: /'
  fi
  if [ -n "$program" ]; then
    echo "  arc timeline (weldctl's power source, node 10):"
    grep -E '^weldctl: \[.*\] arc: ' "$out/target.log" | sed 's/^weldctl: /    /'
  fi
  grep -E '^weldctl: [0-9]+ cycles' "$out/target.log" | sed 's/^weldctl:/  cycle statistics (qemu TCG, says nothing about real-time latency):/'
  echo "  pictures: $out/offline/joints.png (prediction), $out/compare/joints.png (executed vs predicted)"
  [ ! -f "$out/offline/robot.gif" ] || echo "  the robot: $out/offline/robot.png (instants), $out/offline/robot.gif (the whole weld)"
  echo "  demo took $((SECONDS - t0)) s"
  [ $send_rc -eq 0 ] && [ $target_rc -eq 0 ] && [ $cmp_rc -eq 0 ]
}
