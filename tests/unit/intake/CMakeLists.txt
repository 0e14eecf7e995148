# The path intake: validator (dry run of the core) and the TCP server against a fake cycle.
find_package(Threads REQUIRED)
file(GLOB intake_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(intake_tests ${intake_test_sources})
target_link_libraries(intake_tests PRIVATE arcsym_firmware_intake GTest::gtest_main Threads::Threads
                      arcsym_warnings)
gtest_discover_tests(intake_tests PROPERTIES LABELS unit)
