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

# The fault campaign's handful of seeds on the Linux target: puma-drives injects each seed's
# fault over vcan0 during a weld (weldctl --self-test), the verdict and the record are checked.
if(COMMAND arcsym_add_target_test)
  arcsym_add_target_test(NAME faults.target.campaign
    FILES ${CMAKE_CURRENT_SOURCE_DIR}/campaign_guest.sh
          ${PROJECT_SOURCE_DIR}/firmware/config/weldctl.toml
    COMMAND sh /files/campaign_guest.sh 1 3
    TIMEOUT 300
    EXPECT_OUTPUT "^campaign: 3 seeds, all passed$"
    TARGET_RUN_ARGS --cpus 2
    LABELS faults weldctl)
  set_tests_properties(faults.target.campaign PROPERTIES RUN_SERIAL TRUE)
endif()
