find_package(orocos_kdl REQUIRED)

file(GLOB kinematics_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(kinematics_tests ${kinematics_test_sources})
target_link_libraries(kinematics_tests PRIVATE arcsym_kinematics GTest::gtest_main arcsym_warnings)
# KDL is the independent reference for FK and the Jacobian.
target_include_directories(kinematics_tests SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(kinematics_tests PRIVATE ${orocos_kdl_LIBRARIES})
gtest_discover_tests(kinematics_tests PROPERTIES LABELS unit)

# Heap use of the per-cycle function, counted by replacing the allocation functions in a
# process of its own (so gtest's own allocations elsewhere do not matter).
add_executable(kinematics_no_heap_test no_heap_main.cpp)
target_link_libraries(kinematics_no_heap_test PRIVATE arcsym_kinematics arcsym_test_heap_counter
                      arcsym_warnings)
add_test(NAME kinematics.no_heap_in_10000_cycles COMMAND kinematics_no_heap_test)
set_tests_properties(kinematics.no_heap_in_10000_cycles PROPERTIES LABELS unit)

# The built library must not even reference the heap or the exception machinery.
add_test(NAME kinematics.no_heap_or_exception_symbols
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.sh $<TARGET_FILE:arcsym_kinematics>)
set_tests_properties(kinematics.no_heap_or_exception_symbols PROPERTIES LABELS unit)
