#!/bin/sh
# Runs inside the Linux target for `tools/arcsym demo`: six emulated drives on vcan0 (CPU 1) as
# the cell describes them (/files/cell.toml, resting at its home), weldctl on CPU 0 on the same
# cell, recording the executed trajectory into the share, until the run ends. With
# /files/power-source (a node id) the emulator also plays the welding power source.
set -u
. /etc/arcsym/emulated-drives.sh
# The drives must hold their socket before weldctl brings them up.
ps=""
[ -s /files/power-source ] && ps="--power-source $(cat /files/power-source)"
# shellcheck disable=SC2086  # $ps is empty or two words
start_drives /tmp/drives.log --cell /files/cell.toml $ps || exit 1
weldctl --config /files/weldctl.toml --record /share/executed.csv --exit-after-run
rc=$?
stop_drives
cat /tmp/drives.log
exit $rc
