# The command-line tools' shared helpers (tools/common): node and number lists, the shared
# options and their refusal convention.
add_executable(tool_support_tests node_list_test.cpp cli_options_test.cpp)
target_link_libraries(tool_support_tests PRIVATE arcsym_tool_support GTest::gtest_main arcsym_warnings)
gtest_discover_tests(tool_support_tests PROPERTIES LABELS unit)

# The bus tools' command lines: refusals one line and exit 2 in all three.
if(TARGET puma-drives AND TARGET drive-master AND TARGET can-rtt)
  add_test(NAME tools.bus_tools_cli
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools_cli_test.sh $<TARGET_FILE:puma-drives>
                   $<TARGET_FILE:drive-master> $<TARGET_FILE:can-rtt>)
  set_tests_properties(tools.bus_tools_cli PROPERTIES LABELS unit)
endif()
