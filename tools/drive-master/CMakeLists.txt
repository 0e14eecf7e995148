# drive-master: command-line CANopen master (arcsym_hal over SocketCAN) for tests and users.
find_package(CLI11 REQUIRED)
add_executable(drive-master src/main.cpp src/trajectory.cpp)
target_link_libraries(drive-master PRIVATE arcsym_hal arcsym_tool_support CLI11::CLI11 arcsym_warnings)
# Static linking and the sanitizers exclude each other; the target image takes the release build.
if(NOT ARCSYM_SANITIZE)
  arcsym_target_binary(drive-master)
endif()
