# weldctl end to end on the Linux target, fed from the host by weldpath (label "target").
foreach(case weld reject kill csv program noarc)
  add_test(NAME weldctl.target.${case}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_case.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR} ${case})
  set_tests_properties(weldctl.target.${case} PROPERTIES LABELS "target;weldctl" TIMEOUT 400
                       FIXTURES_REQUIRED arcsym_target_image RUN_SERIAL TRUE)
endforeach()

# Another robot end to end: the UR5e cell read by the emulated drives and weldctl alike, its
# self-test, then a weld streamed from the host, executed as predicted on the same cell.
add_test(NAME weldctl.target.cell
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cell_case.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(weldctl.target.cell PROPERTIES LABELS "target;weldctl" TIMEOUT 400
                     FIXTURES_REQUIRED arcsym_target_image RUN_SERIAL TRUE)

# weldctl --self-test on the host (simulated drives; label "weldctl"): the passing run, a fault
# the supervisor finds in the approach, an approach speed above the velocity limits and another
# rejected configuration, a missing CAN interface.
if(TARGET weldctl)
  foreach(case pass fault fastapproach badconfig nocan)
    add_test(NAME weldctl.self_test.${case}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/self_test_case.sh $<TARGET_FILE:weldctl>
                     ${PROJECT_SOURCE_DIR}/firmware/config/weldctl.toml
                     ${CMAKE_CURRENT_BINARY_DIR}/self_test.${case} ${case})
    set_tests_properties(weldctl.self_test.${case} PROPERTIES LABELS weldctl TIMEOUT 90)
  endforeach()
endif()

# weldctl --self-test 1 on the Linux target with puma-drives on vcan0, as the post-update health
# check runs it: passes, no heap allocation in the cycle.
if(COMMAND arcsym_add_target_test)
  arcsym_add_target_test(NAME weldctl.target.self_test
    FILES ${CMAKE_CURRENT_SOURCE_DIR}/self_test_guest.sh
          ${PROJECT_SOURCE_DIR}/firmware/config/weldctl.toml
    COMMAND sh /files/self_test_guest.sh
    TIMEOUT 120
    EXPECT_OUTPUT "^weldctl: self-test passed: .*heap allocations during the run: 0$"
    TARGET_RUN_ARGS --cpus 2
    LABELS weldctl)
  set_tests_properties(weldctl.target.self_test PROPERTIES RUN_SERIAL TRUE)
endif()

# The intake under attack on the host (label "weldctl"): a weld streamed with the key to
# weldctl --sim completes while 200 hostile connections hammer the intake; the overruns with and
# without the attack are printed (docs/reliability.md). And the start-up refusals of an open
# non-loopback intake and of a readable key file.
if(TARGET weldctl AND TARGET weldpath)
  add_executable(intake_attack intake_attack.cpp)
  target_link_libraries(intake_attack PRIVATE arcsym_warnings)
  add_test(NAME weldctl.intake_attack
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/attack_case.sh $<TARGET_FILE:weldctl>
                   $<TARGET_FILE:weldpath> $<TARGET_FILE:intake_attack>
                   ${PROJECT_SOURCE_DIR}/firmware/target/weldctl.toml
                   ${CMAKE_CURRENT_BINARY_DIR}/intake_attack.run)
  set_tests_properties(weldctl.intake_attack PROPERTIES LABELS weldctl TIMEOUT 120)
endif()
