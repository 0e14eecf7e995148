# firmware: weldctl, the cycle executive and supervisor, and its path intake.
# arcsym_firmware holds everything but main(): the cycle, the supervisor, the protocol codec
# (shared with weldpath, the client), the intake server. Real-time rules apply to all of it.
file(GLOB firmware_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER firmware_sources EXCLUDE REGEX ".*/weldctl_main\\.cpp$")
add_library(arcsym_firmware STATIC ${firmware_sources})
target_include_directories(arcsym_firmware PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(arcsym_firmware PUBLIC arcsym_kinematics arcsym_hal PRIVATE arcsym_rt_rules)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/weldctl_main.cpp)
  find_package(tomlplusplus REQUIRED)
  find_package(Threads REQUIRED)
  add_executable(weldctl src/weldctl_main.cpp)
  target_link_libraries(weldctl PRIVATE arcsym_firmware tomlplusplus::tomlplusplus Threads::Threads
                        arcsym_rt_rules)
  target_compile_definitions(weldctl PRIVATE TOML_EXCEPTIONS=0)
  arcsym_target_binary(weldctl)
endif()
