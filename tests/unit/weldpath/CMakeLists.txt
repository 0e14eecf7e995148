add_executable(weldpath_tests simulation_test.cpp)
target_link_libraries(weldpath_tests PRIVATE weldpath_lib GTest::gtest_main arcsym_warnings)
gtest_discover_tests(weldpath_tests PROPERTIES LABELS unit)

# The command line as a user meets it: outputs, one-line errors, repeatable runs.
add_test(NAME weldpath.cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:weldpath>
                                   ${CMAKE_CURRENT_BINARY_DIR}/cli)
set_tests_properties(weldpath.cli PROPERTIES LABELS unit)
