# Unit tests of hal/ (no CAN, no qemu); the master is also run against the drive emulator's
# nodes on an in-process bus (../rigs/emulated_bus.hpp).
add_executable(hal_unit_tests
  codec_test.cpp
  sdo_client_test.cpp
  pdo_test.cpp
  cia402_test.cpp
  joint_encoder_test.cpp
  bus_load_test.cpp
  sim_drive_bus_test.cpp
  master_emulator_test.cpp
  master_failure_test.cpp
  no_heap_test.cpp
  fault_queue_test.cpp
  socketcan_test.cpp
)
target_link_libraries(hal_unit_tests PRIVATE arcsym_hal puma_drives_core arcsym_test_heap_counter
                      GTest::gtest_main arcsym_warnings)
target_include_directories(hal_unit_tests PRIVATE ${ARCSYM_TEST_RIGS})
gtest_discover_tests(hal_unit_tests PROPERTIES LABELS "unit;hal")
