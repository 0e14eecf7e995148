# The command-line tools' shared helpers (tools/common).
add_executable(tool_support_tests node_list_test.cpp)
target_link_libraries(tool_support_tests PRIVATE arcsym_tool_support GTest::gtest_main arcsym_warnings)
gtest_discover_tests(tool_support_tests PROPERTIES LABELS unit)
