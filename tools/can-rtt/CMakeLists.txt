# can-rtt: the per-cycle SocketCAN round trip of arcsym_hal's CANopen master, for the target.
find_package(CLI11 REQUIRED)
add_executable(can-rtt src/main.cpp)
target_link_libraries(can-rtt PRIVATE arcsym_hal arcsym_tool_support CLI11::CLI11 arcsym_warnings)
# Static linking and the sanitizers exclude each other; the target image takes the release build.
if(NOT ARCSYM_SANITIZE)
  arcsym_target_binary(can-rtt)
endif()
