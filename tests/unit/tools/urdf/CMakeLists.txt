# The URDF reader (urdfdom) and its independent oracle, KDL built from the same URDF files by
# kdl_parser. Host-only, like the reader.
find_package(orocos_kdl REQUIRED)
# kdl_parser's CMake package drags in ROS's urdf -> pluginlib -> ament_cmake chain, which runs a
# Python that must have ament_package (the configure fails with another python3 first on PATH);
# the library needs none of it, so it is found as a plain library and header.
find_library(KDL_PARSER_LIBRARY kdl_parser REQUIRED)
find_path(KDL_PARSER_INCLUDE_DIR kdl_parser/kdl_parser.hpp REQUIRED)

file(GLOB urdf_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(urdf_tests ${urdf_test_sources})
target_compile_definitions(urdf_tests PRIVATE
  ARCSYM_URDF_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  ARCSYM_CELLS_DIR="${PROJECT_SOURCE_DIR}/firmware/cells")
target_include_directories(urdf_tests SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS} ${KDL_PARSER_INCLUDE_DIR})
target_link_libraries(urdf_tests PRIVATE arcsym_urdf arcsym_firmware_config GTest::gtest_main
                      ${KDL_PARSER_LIBRARY} ${orocos_kdl_LIBRARIES} arcsym_warnings)
gtest_discover_tests(urdf_tests PROPERTIES LABELS unit)
