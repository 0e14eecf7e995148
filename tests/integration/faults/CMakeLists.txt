# Nothing lost (label "faults"): a run cut by SIGTERM or by the host vanishing mid-stream keeps a
# complete record and log up to its stop (weldctl --sim on the host); on the Linux target, a
# SIGKILL of weldctl mid-weld leaves the drives quick-stopped by their own heartbeat consumer.
if(TARGET weldctl AND TARGET weldpath)
  foreach(case sigterm host_gone)
    add_test(NAME faults.nothing_lost.${case}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/nothing_lost_case.sh ${PROJECT_SOURCE_DIR}
                     $<TARGET_FILE:weldctl> $<TARGET_FILE:weldpath>
                     ${CMAKE_CURRENT_BINARY_DIR}/nothing_lost.${case} ${case})
    set_tests_properties(faults.nothing_lost.${case} PROPERTIES LABELS "weldctl;faults" TIMEOUT 120)
  endforeach()
endif()

if(COMMAND arcsym_add_target_test)
  arcsym_add_target_test(NAME faults.target.sigkill
    FILES ${CMAKE_CURRENT_SOURCE_DIR}/sigkill_guest.sh
          ${PROJECT_SOURCE_DIR}/firmware/config/weldctl.toml
    COMMAND sh /files/sigkill_guest.sh
    TIMEOUT 180
    EXPECT_OUTPUT "^sigkill: all six drives quick-stopped by their heartbeat consumer$"
    TARGET_RUN_ARGS --cpus 2
    LABELS faults weldctl)
  set_tests_properties(faults.target.sigkill PROPERTIES RUN_SERIAL TRUE)
endif()
