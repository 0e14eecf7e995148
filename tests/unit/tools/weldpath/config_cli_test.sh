#!/usr/bin/env bash
# `weldpath config` as an integrator meets it: a weldctl.toml for a cell and the placement.json
# `weldpath place` wrote, from the shipped template, comments kept, accepted by weldctl itself
# (--check-config); bad requests refused with one line, and nothing written.
# usage: config_cli_test.sh WELDPATH WELDCTL SOURCE_ROOT WORKDIR
set -uo pipefail
wp=$1 weldctl=$2 root=$3 work=$4
rm -rf "$work" && mkdir -p "$work"
fail=0
check() { if eval "$2"; then echo "ok: $1"; else echo "FAIL: $1"; fail=1; fi; }
template="$root/firmware/config/weldctl.toml"

# The parts of a placement.json config reads (weldpath place writes more).
cat >"$work/placement.json" <<'JSON'
{
  "placement": {"x": 0.356592, "y": 0.0620453, "z": 0.151352, "yaw": 0.282006},
  "placement_arg": "0.356592,0.0620453,0.151352,0.282006",
  "theta_lambda_rad": [1.074223, -0.697492, 2.736508, -0.065876, 1.26482, -0.883912]
}
JSON
"$wp" config --from "$template" --placement "$work/placement.json" --strategy mean --k-null 5 \
  --set bus.interface='"sim"' --set bus.heartbeat_ms=50 --unset home.theta \
  --out "$work/weldctl.toml" 2>"$work/config.err"
rc=$?
cat "$work/config.err"
check "config exits 0 and says what it wrote" "[ $rc -eq 0 ] && grep -q 'config: wrote .*weldctl.toml (strategy mean, cell puma560-torch)' '$work/config.err'"
check "the placement as given, roll and pitch 0" \
  "grep -qx 'xyz = \[0.356592, 0.0620453, 0.151352\]' '$work/weldctl.toml' && grep -qx 'yaw = 0.282006' '$work/weldctl.toml' && grep -qx 'roll = 0' '$work/weldctl.toml'"
check "theta_bar is the placement's theta_Lambda (mean strategy)" \
  "grep -qx 'theta_bar = \[1.074223, -0.697492, 2.736508, -0.065876, 1.26482, -0.883912\]' '$work/weldctl.toml'"
check "the set values, the comment after k_null kept" \
  "grep -qx 'interface = \"sim\"' '$work/weldctl.toml' && grep -q '^k_null = 5  *# h = -k grad z' '$work/weldctl.toml'"
check "[home] theta is gone: the cell's home applies" "! grep -q '^theta = ' '$work/weldctl.toml'"
# Only the lines asked for differ from the template: strategy, theta_bar, k_null, interface,
# heartbeat_ms, xyz, yaw; roll and pitch added; home's theta removed.
changed=$(diff "$template" "$work/weldctl.toml" | grep -c '^>')
removed=$(diff "$template" "$work/weldctl.toml" | grep -c '^<')
check "every other line and comment of the template kept (9 lines in, 8 out: $changed, $removed)" \
  "[ $changed -eq 9 ] && [ $removed -eq 8 ]"
check "weldctl accepts it (--check-config)" "'$weldctl' --config '$work/weldctl.toml' --check-config >'$work/check.out' 2>&1"

# With strategy mid a placement.json's theta_Lambda is not a theta_bar: mid uses theta_R.
"$wp" config --from "$template" --placement "$work/placement.json" >"$work/mid.toml" 2>/dev/null
check "to stdout; strategy mid keeps theta_bar commented out" \
  "grep -q '^# theta_bar = ' '$work/mid.toml' && grep -q '^strategy = \"mid\"' '$work/mid.toml'"

# Refusals: one line, exit 1, no file.
refused() {  # refused NAME PATTERN ARGS...
  local name=$1 pattern=$2
  shift 2
  "$wp" config --from "$template" --out "$work/$name.toml" "$@" >"$work/$name.out" 2>"$work/$name.err"
  local rc=$? ok=0
  # The pattern is matched here, not in check's eval: it holds quotes.
  [ $rc -eq 1 ] && [ "$(wc -l <"$work/$name.err")" -eq 1 ] && grep -q -- "$pattern" "$work/$name.err" &&
    [ ! -e "$work/$name.toml" ] && ok=1
  check "$name: exit 1, one line: $pattern" "[ $ok -eq 1 ]"
}
refused bad-strategy "--strategy must be none, mid or mean, not 'fast'" --strategy fast
refused bad-value "would not be read by weldctl: .*bad-value.toml:12: controller.strategy" --set controller.strategy='"fast"'
refused no-dot "--set wants SECTION.KEY (e.g. bus.interface), not 'strategy'" --set strategy=1
refused no-equals "--set wants SECTION.KEY=VALUE, not 'bus.interface'" --set bus.interface
refused mean-without-bar "would not be read by weldctl" --strategy mean
refused no-cell "would not be read by weldctl: .*missing.toml" --cell missing.toml
refused bad-placement "--placement" --placement 1,2,3

exit $fail
