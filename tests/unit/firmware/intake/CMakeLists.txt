# The path intake: validator (dry run of the core) and the TCP server against a fake cycle.
find_package(Threads REQUIRED)
add_executable(intake_tests path_validator_test.cpp path_validator_verdicts_test.cpp intake_server_test.cpp
                            intake_auth_test.cpp reset_fault_test.cpp intake_rejections_test.cpp
                            intake_stalled_status_test.cpp)
target_link_libraries(intake_tests PRIVATE arcsym_firmware_intake GTest::gtest_main Threads::Threads
                      arcsym_warnings)
target_include_directories(intake_tests PRIVATE ${ARCSYM_TEST_RIGS})
gtest_discover_tests(intake_tests PROPERTIES LABELS unit)

# No heap in the intake loop, by the heap counter (operator new only in sanitizer builds, whose
# malloc ASan owns).
add_executable(intake_no_heap_tests intake_no_heap_test.cpp)
target_link_libraries(intake_no_heap_tests PRIVATE arcsym_firmware_intake arcsym_test_heap_counter
                      GTest::gtest_main Threads::Threads arcsym_warnings)
target_include_directories(intake_no_heap_tests PRIVATE ${ARCSYM_TEST_RIGS})
gtest_discover_tests(intake_no_heap_tests PROPERTIES LABELS unit)
