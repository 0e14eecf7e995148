# arcsym_kinematics: the static-allocation core. Depends on Eigen only; no OS calls.
file(GLOB kinematics_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(arcsym_kinematics STATIC ${kinematics_sources})
target_include_directories(arcsym_kinematics PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(arcsym_kinematics PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:arcsym_rt_rules>)
# EIGEN_NO_MALLOC turns any heap use inside Eigen into a failed eigen_assert; src/eigen_checked.hpp
# keeps that assertion live when NDEBUG is set (release), so a fixed-size slip cannot hide.
target_compile_definitions(arcsym_kinematics PRIVATE EIGEN_NO_MALLOC)
