# Unit tests of the drive emulator's nodes (tools/puma-drives): the drive's and the power
# source's object dictionaries, state machines and PDOs, frame in, frame out, and their EDS files
# against the dictionaries they describe (no CAN, no qemu).
add_executable(puma_drives_tests drive_node_test.cpp power_source_node_test.cpp
                                 drive_dictionary_test.cpp eds_test.cpp)
target_compile_definitions(puma_drives_tests PRIVATE
  ARCSYM_PUMA_EDS="${PROJECT_SOURCE_DIR}/tools/puma-drives/puma-drive.eds"
  ARCSYM_POWER_SOURCE_EDS="${PROJECT_SOURCE_DIR}/tools/puma-drives/power-source.eds")
target_link_libraries(puma_drives_tests PRIVATE puma_drives_core arcsym_hal GTest::gtest_main
                      arcsym_warnings)
target_include_directories(puma_drives_tests PRIVATE ${ARCSYM_TEST_RIGS})
gtest_discover_tests(puma_drives_tests PROPERTIES LABELS unit)
