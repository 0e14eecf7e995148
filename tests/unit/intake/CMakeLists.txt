# The path intake: validator (dry run of the core) and the TCP server against a fake cycle.
find_package(Threads REQUIRED)
add_executable(intake_tests path_validator_test.cpp path_validator_verdicts_test.cpp intake_server_test.cpp
                            intake_auth_test.cpp reset_fault_test.cpp intake_rejections_test.cpp
                            intake_stalled_status_test.cpp)
target_link_libraries(intake_tests PRIVATE arcsym_firmware_intake GTest::gtest_main Threads::Threads
                      arcsym_warnings)
gtest_discover_tests(intake_tests PROPERTIES LABELS unit)

# Its host side in weldpath: path files (CSV, APT-CL) and `weldpath send` against the server.
add_executable(intake_host_tests path_files_test.cpp send_test.cpp)
target_link_libraries(intake_host_tests PRIVATE weldpath_lib GTest::gtest_main Threads::Threads
                      arcsym_warnings)
gtest_discover_tests(intake_host_tests PROPERTIES LABELS unit)

# `weldpath check` on the command line: exit statuses and one-line errors.
add_test(NAME intake.weldpath_check_cli
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_cli_test.sh $<TARGET_FILE:weldpath>
                 ${CMAKE_CURRENT_BINARY_DIR}/check_cli)
set_tests_properties(intake.weldpath_check_cli PROPERTIES LABELS unit)

# No heap in the intake loop: counted by interposing malloc, which the sanitizers own.
if(NOT ARCSYM_SANITIZE)
  add_executable(intake_no_heap_tests intake_no_heap_test.cpp)
  target_link_libraries(intake_no_heap_tests PRIVATE arcsym_firmware_intake GTest::gtest_main
                        Threads::Threads arcsym_warnings)
  gtest_discover_tests(intake_no_heap_tests PROPERTIES LABELS unit)
endif()
