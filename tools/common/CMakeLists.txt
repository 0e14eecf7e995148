# The command-line tools' shared helpers (can-utils' lib.c in spirit): node lists and the
# real-time set-up of a tool's process. Their clock is the HAL's (arcsym/hal/clock.hpp).
add_library(arcsym_tool_support STATIC src/node_list.cpp src/tool_realtime.cpp)
target_include_directories(arcsym_tool_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(arcsym_tool_support PRIVATE arcsym_warnings)
