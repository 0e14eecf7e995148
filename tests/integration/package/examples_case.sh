#!/usr/bin/env bash
# examples/ against a staged install of this build, as an integrator builds it: find_package
# through CMAKE_PREFIX_PATH, then pkg-config alone. Each example checks its own result and exits
# non-zero when it is wrong.
# usage: examples_case.sh SOURCE_ROOT BUILD_DIR WORK_DIR
set -euo pipefail
root=$1 build=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
stage="$work/stage"
cmake --install "$build" --prefix "$stage" >"$work/install.log"
for f in lib/cmake/arcsym/arcsymConfig.cmake lib/pkgconfig/arcsym.pc lib/libarcsym_kinematics.a \
         include/arcsym/kinematics/controller.hpp include/arcsym/hal/drive_bus.hpp bin/weldpath; do
  [ -e "$stage/$f" ] || { echo "FAIL: the install lacks $f"; exit 1; }
done
# Nothing of the build tree or the source tree may leak into the installed package files.
if grep -rlF -e "$root" -e "$build" "$stage/lib/cmake" "$stage/lib/pkgconfig"; then
  echo "FAIL: the installed CMake/pkg-config files name the build or source tree"; exit 1
fi

cmake -S "$root/examples" -B "$work/examples" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$stage" >"$work/configure.log"
cmake --build "$work/examples" >"$work/build.log" || { cat "$work/build.log"; exit 1; }
"$work/examples/puma_cycle"
"$work/examples/sim_bus"

# pkg-config: the flags alone build and link the core example.
export PKG_CONFIG_PATH="$stage/lib/pkgconfig"
read -ra flags <<<"$(pkg-config --cflags --libs arcsym)"
"${CXX:-c++}" -std=c++20 -O1 "$root/examples/puma_cycle.cpp" "${flags[@]}" -o "$work/puma_cycle.pc"
"$work/puma_cycle.pc" | sed 's/^/pkg-config build: /'
echo "ok: examples built against the staged install ($stage) and passed"
