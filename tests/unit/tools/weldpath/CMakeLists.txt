add_executable(weldpath_tests simulation_test.cpp same_bits_test.cpp program_test.cpp
                              toml_edit_test.cpp)
target_link_libraries(weldpath_tests PRIVATE weldpath_lib GTest::gtest_main arcsym_warnings)
target_include_directories(weldpath_tests PRIVATE ${ARCSYM_TEST_RIGS})
gtest_discover_tests(weldpath_tests PROPERTIES LABELS unit)

# The intake's host side: path files (CSV, APT-CL) and `weldpath send` against the real server
# on loopback with a fake cycle behind it.
find_package(Threads REQUIRED)
add_executable(weldpath_intake_tests path_files_test.cpp send_test.cpp)
target_link_libraries(weldpath_intake_tests PRIVATE weldpath_lib GTest::gtest_main Threads::Threads
                      arcsym_warnings)
target_include_directories(weldpath_intake_tests PRIVATE ${ARCSYM_TEST_RIGS})
# The cell tests read the shipped cells and programs.
target_compile_definitions(weldpath_intake_tests PRIVATE ARCSYM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(weldpath_intake_tests PROPERTIES LABELS unit)

# weldpath place: the placement optimiser and its command line. Coarse cycles and few
# evaluations keep these to seconds.
add_executable(placement_tests placement_test.cpp typed_fixed_point_test.cpp)
target_link_libraries(placement_tests PRIVATE weldpath_lib GTest::gtest_main arcsym_warnings)
gtest_discover_tests(placement_tests PROPERTIES LABELS unit)

add_test(NAME weldpath.place_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/place_cli_test.sh $<TARGET_FILE:weldpath>
                                    ${CMAKE_CURRENT_BINARY_DIR}/place_cli)
set_tests_properties(weldpath.place_cli PROPERTIES LABELS unit)

# `weldpath check` on the command line: exit statuses and one-line errors.
add_test(NAME weldpath.check_cli
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_cli_test.sh $<TARGET_FILE:weldpath>
                 ${CMAKE_CURRENT_BINARY_DIR}/check_cli)
set_tests_properties(weldpath.check_cli PROPERTIES LABELS unit)

# The command line as a user meets it: outputs, one-line errors, repeatable runs.
add_test(NAME weldpath.cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:weldpath>
                                   ${CMAKE_CURRENT_BINARY_DIR}/cli)
set_tests_properties(weldpath.cli PROPERTIES LABELS unit)

# The cell commands on every shipped cell: show, fk against the makers' published poses,
# resolve, simulate of a path file, refusals.
add_test(NAME weldpath.cell_cli
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cell_cli_test.sh $<TARGET_FILE:weldpath>
                 ${PROJECT_SOURCE_DIR}/firmware/cells ${CMAKE_CURRENT_BINARY_DIR}/cell_cli)
set_tests_properties(weldpath.cell_cli PROPERTIES LABELS unit)

# The trajectories to the bit (checksums of `simulate` for the Puma's three strategies and two
# joint-list cells), so a speed-up of the core cannot move them unnoticed.
add_test(NAME weldpath.checksums
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/checksums_test.sh $<TARGET_FILE:weldpath>
                 ${PROJECT_SOURCE_DIR}/firmware/cells ${CMAKE_CURRENT_BINARY_DIR}/checksums)
set_tests_properties(weldpath.checksums PROPERTIES LABELS unit)

# Exported paths and weld programs on the command line: the quarter-saddle CSV, the two-seam
# example program, refusals with file and line, the robot's pictures.
add_test(NAME weldpath.program_cli
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/program_cli_test.sh $<TARGET_FILE:weldpath>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/program_cli)
set_tests_properties(weldpath.program_cli PROPERTIES LABELS unit)

# `weldpath config`: a weldctl.toml from the template for a placement.json, comments kept, and
# accepted by weldctl --check-config; refusals.
add_test(NAME weldpath.config_cli
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/config_cli_test.sh $<TARGET_FILE:weldpath>
                 $<TARGET_FILE:weldctl> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/config_cli)
set_tests_properties(weldpath.config_cli PROPERTIES LABELS unit)
