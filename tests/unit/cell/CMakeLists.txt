# The cell module: its file reader (every form of robot, every refusal) and the derivation of the
# controller's, the master's and the simulated drives' configurations from a cell.
add_executable(cell_tests cell_file_test.cpp cell_configs_test.cpp)
target_link_libraries(cell_tests PRIVATE arcsym_cell_file GTest::gtest_main arcsym_warnings)
# GCC 12 at -O1 with the sanitizers warns maybe-uninitialized inside libstdc++'s std::regex
# (GCC bug 105562, a false positive); the cell tests edit and match text with it.
set_source_files_properties(cell_file_test.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
# The tests read the shipped cells.
target_compile_definitions(cell_tests PRIVATE ARCSYM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(cell_tests PROPERTIES LABELS unit)
