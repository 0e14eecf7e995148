# weldpath: the host tool (simulate now; check/send/status/place as the issues add them).
# Ordinary host C++ (exceptions allowed) around the same core library the firmware links.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(NLopt REQUIRED)  # weldpath place: the placement search
find_package(Threads REQUIRED)

file(GLOB weldpath_lib_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER weldpath_lib_sources EXCLUDE REGEX ".*/main\\.cpp$")
add_library(weldpath_lib STATIC ${weldpath_lib_sources})
target_include_directories(weldpath_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
# arcsym_firmware_intake: the intake protocol codec and the path validator weldctl runs, shared
# by check/send/status so host and firmware judge a path with the same code.
target_link_libraries(weldpath_lib PUBLIC arcsym_kinematics arcsym_hal arcsym_firmware_intake
                      arcsym_firmware_config arcsym_urdf arcsym_tool_support nlohmann_json::nlohmann_json
                      PRIVATE NLopt::nlopt Threads::Threads arcsym_warnings)

# The program file reader shares the start-up files' TOML reader (firmware/src/toml_reader.hpp)
# and its toml++ mode (header-only, no exceptions; toml++ itself is found by firmware/); the
# config command reads its template with the same file reader.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/program_file.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/src/config_command.cpp PROPERTIES
  INCLUDE_DIRECTORIES "${PROJECT_SOURCE_DIR}/firmware/src"
  COMPILE_DEFINITIONS "TOML_HEADER_ONLY=1;TOML_EXCEPTIONS=0")

add_executable(weldpath src/main.cpp)
target_link_libraries(weldpath PRIVATE weldpath_lib CLI11::CLI11 arcsym_warnings)
