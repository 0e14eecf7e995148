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
# The program file reader and the config command read TOML with the cell's TOML reader
# (arcsym/cell/toml_reader.hpp, in arcsym_toml's toml++ mode).
target_link_libraries(weldpath_lib PUBLIC arcsym_kinematics arcsym_hal arcsym_cell_file
                      arcsym_firmware_intake arcsym_firmware_config arcsym_urdf arcsym_tool_support
                      nlohmann_json::nlohmann_json
                      PRIVATE arcsym_toml NLopt::nlopt Threads::Threads arcsym_warnings)

add_executable(weldpath src/main.cpp)
target_link_libraries(weldpath PRIVATE weldpath_lib CLI11::CLI11 arcsym_warnings)
