# The path intake: validator (dry run of the core) and the TCP server against a fake cycle.
find_package(Threads REQUIRED)
add_executable(intake_tests path_validator_test.cpp intake_server_test.cpp)
target_link_libraries(intake_tests PRIVATE arcsym_firmware_intake GTest::gtest_main Threads::Threads
                      arcsym_warnings)
gtest_discover_tests(intake_tests PROPERTIES LABELS unit)

# Its host side in weldpath: path files (CSV, APT-CL) and `weldpath send` against the server.
add_executable(intake_host_tests path_files_test.cpp send_test.cpp)
target_link_libraries(intake_host_tests PRIVATE weldpath_lib GTest::gtest_main Threads::Threads
                      arcsym_warnings)
gtest_discover_tests(intake_host_tests PROPERTIES LABELS unit)
