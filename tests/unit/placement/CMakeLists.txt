# weldpath place: the placement optimiser and its command line. Coarse cycles and few
# evaluations keep these to seconds.
add_executable(placement_tests placement_test.cpp typed_fixed_point_test.cpp)
target_link_libraries(placement_tests PRIVATE weldpath_lib GTest::gtest_main arcsym_warnings)
gtest_discover_tests(placement_tests PROPERTIES LABELS unit)

add_test(NAME placement.cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/place_cli_test.sh $<TARGET_FILE:weldpath>
                                    ${CMAKE_CURRENT_BINARY_DIR}/cli)
set_tests_properties(placement.cli PROPERTIES LABELS unit)
