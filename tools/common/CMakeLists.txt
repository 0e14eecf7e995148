# The command-line tools' shared helpers (can-utils' lib.c in spirit): node lists, number lists,
# the options and the refusal convention they share (CLI11), and the real-time set-up of a
# tool's process. Their clock is the HAL's (arcsym/hal/clock.hpp).
find_package(CLI11 REQUIRED)
add_library(arcsym_tool_support STATIC src/node_list.cpp src/number_list.cpp src/cli_options.cpp
                                       src/tool_realtime.cpp)
target_include_directories(arcsym_tool_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(arcsym_tool_support PUBLIC CLI11::CLI11 PRIVATE arcsym_warnings)
