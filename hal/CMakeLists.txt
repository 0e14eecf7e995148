# arcsym_hal: the drive-bus interface, the CANopen codec and master, the SocketCAN backend,
# the in-process bus and the simulated drives. Real-time rules: no exceptions, no RTTI.
add_library(arcsym_hal STATIC
  src/drive_bus.cpp
  src/joint_encoder.cpp
  src/bus_load.cpp
  src/clock.cpp
  src/canopen/codec.cpp
  src/canopen/cia402.cpp
  src/canopen/sdo_client.cpp
  src/canopen/nmt.cpp
  src/canopen/emcy.cpp
  src/canopen/pdo.cpp
  src/canopen/power_source.cpp
  src/canopen/bring_up.cpp
  src/canopen/master_config.cpp
  src/canopen/master.cpp
  src/bus/inproc_bus.cpp
  src/socketcan/socketcan_transport.cpp
  src/socketcan/socketcan_drive_bus.cpp
  src/sim/sim_drive_bus.cpp
  src/sim/sim_power_source.cpp
)
target_include_directories(arcsym_hal PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(arcsym_hal PRIVATE $<BUILD_INTERFACE:arcsym_rt_rules>)
target_compile_features(arcsym_hal PUBLIC cxx_std_20)

# UBSan's vptr check needs RTTI of every polymorphic class it sees; arcsym_hal has none
# (-fno-rtti), so code that uses its interfaces is compiled without that one check.
if(ARCSYM_SANITIZE)
  target_compile_options(arcsym_hal INTERFACE -fno-sanitize=vptr)
endif()
