file(GLOB firmware_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(firmware_tests ${firmware_test_sources})
target_link_libraries(firmware_tests PRIVATE arcsym_firmware_config GTest::gtest_main arcsym_warnings)
gtest_discover_tests(firmware_tests PROPERTIES LABELS unit)
