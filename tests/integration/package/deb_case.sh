#!/usr/bin/env bash
# The Debian package: cpack in the build tree, then the package unpacked into a staged root
# (dpkg -x: no root needed, nothing installed on this machine) and its weldpath run from there.
# usage: deb_case.sh BUILD_DIR WORK_DIR
set -euo pipefail
build=$1 work=$2
rm -rf "$work" && mkdir -p "$work"
(cd "$build" && cpack -G DEB -B "$work/out" >"$work/cpack.log" 2>&1) || { cat "$work/cpack.log"; exit 1; }
deb=$(ls "$work"/out/arcsym_*.deb)
dpkg-deb --info "$deb" | grep -E '^ (Package|Version|Architecture|Depends):'
dpkg-deb --contents "$deb" >"$work/contents.txt"
grep -q '\./usr/bin/weldpath$' "$work/contents.txt" || { echo "FAIL: no /usr/bin/weldpath"; exit 1; }
grep -q '\./usr/lib/cmake/arcsym/arcsymConfig.cmake$' "$work/contents.txt" ||
  { echo "FAIL: no CMake package in the .deb"; exit 1; }
dpkg -x "$deb" "$work/root"
"$work/root/usr/bin/weldpath" --help >"$work/help.txt"
grep -q 'simulate' "$work/help.txt" || { echo "FAIL: weldpath --help lists no simulate"; cat "$work/help.txt"; exit 1; }
"$work/root/usr/bin/weldctl" --help >/dev/null
echo "ok: $(basename "$deb") unpacked; its weldpath --help and weldctl --help run"
