# firmware: weldctl, the cycle executive and supervisor, and its path intake.
# Real-time rules (no exceptions, no RTTI, no heap in the cycle) apply to all of it.

add_subdirectory(cell)

# The cycle: state machine, supervisor, status, configuration types.
add_library(arcsym_firmware STATIC
  src/controller_status.cpp
  src/weldctl_config.cpp
  src/path_step.cpp
  src/supervisor.cpp
  src/timing_histogram.cpp
  src/weld_controller.cpp
  src/arc_sequence.cpp
)
target_include_directories(arcsym_firmware PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(arcsym_firmware PUBLIC arcsym_cell arcsym_kinematics arcsym_hal PRIVATE $<BUILD_INTERFACE:arcsym_rt_rules>)

# The path intake: protocol codec (shared with weldpath, the client), validator, TCP server.
file(GLOB intake_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/protocol*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/intake*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/path_validator*.cpp)
add_library(arcsym_firmware_intake STATIC ${intake_sources})
target_link_libraries(arcsym_firmware_intake PUBLIC arcsym_firmware
                      PRIVATE arcsym_cell_file $<BUILD_INTERFACE:arcsym_rt_rules>)

# The hard-timed loop, weldctl's and the tests': it reads the process's heap counter
# (g_heap_calls), which the program linking it defines (weldctl: src/heap_counter.cpp).
add_library(arcsym_firmware_cycle STATIC src/cycle_loop.cpp)
target_link_libraries(arcsym_firmware_cycle PUBLIC arcsym_firmware PRIVATE $<BUILD_INTERFACE:arcsym_rt_rules>)

# The weldctl.toml reader (over the cell's file reader and its TOML reader).
add_library(arcsym_firmware_config STATIC src/config_file.cpp)
target_link_libraries(arcsym_firmware_config PUBLIC arcsym_firmware arcsym_cell_file
                      PRIVATE $<BUILD_INTERFACE:arcsym_toml> $<BUILD_INTERFACE:arcsym_rt_rules>)

# weldctl itself: threads, the hard-timed loop, heap accounting.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/weldctl_main.cpp)
  find_package(Threads REQUIRED)
  add_executable(weldctl src/weldctl_main.cpp src/weldctl_app.cpp src/weldctl_bus.cpp
                         src/weldctl_self_test.cpp src/weldctl_log.cpp src/weldctl_report.cpp
                         src/realtime_setup.cpp src/heap_counter.cpp)
  target_link_libraries(weldctl PRIVATE arcsym_firmware_config arcsym_firmware_intake
                        arcsym_firmware_cycle Threads::Threads arcsym_rt_rules)
  # Count every malloc/calloc/realloc of the process (see src/heap_counter.cpp).
  target_link_options(weldctl PRIVATE -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc)
  arcsym_target_binary(weldctl)
endif()
