# Unit tests of hal/ and of the drive emulator's node logic (no CAN, no qemu).
add_executable(hal_unit_tests
  codec_test.cpp
  sdo_client_test.cpp
  pdo_test.cpp
  cia402_test.cpp
  joint_encoder_test.cpp
  bus_load_test.cpp
  drive_node_test.cpp
  power_source_node_test.cpp
  drive_dictionary_test.cpp
  eds_test.cpp
  sim_drive_bus_test.cpp
  master_emulator_test.cpp
  master_failure_test.cpp
  no_heap_test.cpp
  socketcan_test.cpp
)
target_compile_definitions(hal_unit_tests PRIVATE
  ARCSYM_PUMA_EDS="${PROJECT_SOURCE_DIR}/tools/puma-drives/puma-drive.eds"
  ARCSYM_POWER_SOURCE_EDS="${PROJECT_SOURCE_DIR}/tools/puma-drives/power-source.eds")
target_link_libraries(hal_unit_tests PRIVATE arcsym_hal puma_drives_core GTest::gtest_main arcsym_warnings)
gtest_discover_tests(hal_unit_tests PROPERTIES LABELS "unit;hal")
