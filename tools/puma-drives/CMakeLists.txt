# puma-drives: the drive emulator (and the welding power source beside the drives). The node
# logic is a library of its own so that the unit tests run the CANopen master against it over
# the in-process bus; main.cpp is the socket loop.
find_package(CLI11 REQUIRED)

add_library(puma_drives_core STATIC src/object_dictionary.cpp src/node_services.cpp
            src/drive_node.cpp src/power_source_node.cpp src/drive_set.cpp)
target_include_directories(puma_drives_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(puma_drives_core PUBLIC arcsym_hal arcsym_cell PRIVATE arcsym_warnings)

add_executable(puma-drives src/main.cpp)
# The cell reader (no URDF reader: the emulator is a static target program).
target_link_libraries(puma-drives PRIVATE puma_drives_core arcsym_cell_file arcsym_tool_support CLI11::CLI11
                      arcsym_warnings)
# Static linking and the sanitizers exclude each other; the target image takes the release build.
if(NOT ARCSYM_SANITIZE)
  arcsym_target_binary(puma-drives)
endif()
