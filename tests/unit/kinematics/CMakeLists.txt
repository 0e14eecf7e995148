find_package(orocos_kdl REQUIRED)

file(GLOB kinematics_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(kinematics_tests ${kinematics_test_sources})
target_link_libraries(kinematics_tests PRIVATE arcsym_kinematics GTest::gtest_main arcsym_warnings)
# KDL is the independent reference for FK and the Jacobian.
target_include_directories(kinematics_tests SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(kinematics_tests PRIVATE ${orocos_kdl_LIBRARIES})
gtest_discover_tests(kinematics_tests PROPERTIES LABELS unit)
