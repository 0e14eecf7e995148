# Smoke tests of the Linux target itself (label "target"): bring-up, the CAN bus, the runner's
# exit-status, quoting, timeout, file-in, file-share and port-forward paths. Each boots the target once
# (~3 s here under TCG), so keep them few and short.
include(${CMAKE_CURRENT_SOURCE_DIR}/target_test.cmake)

# vcan0 is up and a frame sent with cansend comes back through candump; the candump log leaves
# the target through the share and is checked on the host.
arcsym_add_target_test(NAME target.vcan_roundtrip
  ARTIFACTS
  COMMAND sh -c [[
    set -e
    ip link show vcan0 | grep -q 'UP,LOWER_UP'
    candump -L -n 3 vcan0 > /share/candump.log &
    # candump must hold its socket before anything is sent: wait for its receive-list entry.
    i=0; until grep -q '^ *vcan0 ' /proc/net/can/rcvlist_all; do i=$((i+1)); [ $i -lt 100 ]; sleep 0.05; done
    cansend vcan0 080#
    cansend vcan0 203#0F00E8030000
    cansend vcan0 701#05
    wait
  ]]
  CHECK ${CMAKE_CURRENT_SOURCE_DIR}/check-candump.sh candump.log 080 203 701)

# What init brings up is there: lo, eth0 with qemu's addresses, vcan0, the modules, the tools.
# The check script reaches the target through FILES.
arcsym_add_target_test(NAME target.bringup
  FILES ${CMAKE_CURRENT_SOURCE_DIR}/guest/bringup-check.sh
  COMMAND sh /files/bringup-check.sh
  EXPECT_OUTPUT "^bringup-check: ok")

# target-run exits with the command's own status.
arcsym_add_target_test(NAME target.exit_status COMMAND sh -c "exit 7" EXPECT_STATUS 7)

# Arguments reach the command byte for byte: spaces, quotes, $, globs.
arcsym_add_target_test(NAME target.argv_quoting
  COMMAND sh -c [[printf '<%s>' "$@"; echo]] argv0 "a b" "it's" [[$HOME]] "*" ""
  EXPECT_OUTPUT [[^<a b><it's><\$HOME><\*><>$]])

# A command that outlives --timeout is killed, and target-run says so with status 124.
arcsym_add_target_test(NAME target.timeout COMMAND sleep 600 TIMEOUT 12 EXPECT_STATUS 124)

# A TCP forward from 127.0.0.1 on the host reaches a server in the target (weldctl's path).
add_test(NAME target.port_forward
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/port-forward-test.sh ${ARCSYM_TARGET_SOURCE_ROOT})
set_tests_properties(target.port_forward PROPERTIES
  LABELS target TIMEOUT 90 FIXTURES_REQUIRED arcsym_target_image)
