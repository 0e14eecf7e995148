# The intake protocol's codec on hand-built frames, good and corrupt.
add_executable(protocol_tests protocol_frame_test.cpp protocol_messages_test.cpp)
target_link_libraries(protocol_tests PRIVATE arcsym_firmware_intake GTest::gtest_main arcsym_warnings)
gtest_discover_tests(protocol_tests PROPERTIES LABELS unit)
