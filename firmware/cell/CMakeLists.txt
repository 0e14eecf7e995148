# The cell: the robot, torch and drives of one welding cell as data, between the core and HAL
# below and the firmware and tools above. arcsym_cell holds the model, the built-in cell and the
# derivation of every other module's configuration from a cell; arcsym_cell_file reads cell
# files (TOML, and through a reader the caller passes, URDF). The static target programs link
# both; only host programs hand the reader a URDF reader (tools/urdf).

# toml++ header-only in its no-exceptions mode, for every file reader of the project (the cell
# file, weldctl.toml, weld programs): Debian's shared libtomlplusplus is built with exceptions,
# and the target binaries are static anyway. One set of definitions for every file that
# includes it.
find_path(TOMLPP_INCLUDE_DIR toml++/toml.h REQUIRED)
add_library(arcsym_toml INTERFACE)
target_include_directories(arcsym_toml SYSTEM INTERFACE $<BUILD_INTERFACE:${TOMLPP_INCLUDE_DIR}>)
target_compile_definitions(arcsym_toml INTERFACE TOML_HEADER_ONLY=1 TOML_EXCEPTIONS=0)

add_library(arcsym_cell STATIC src/cell.cpp src/cell_configs.cpp)
target_include_directories(arcsym_cell PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(arcsym_cell PUBLIC arcsym_kinematics arcsym_hal
                      PRIVATE $<BUILD_INTERFACE:arcsym_rt_rules>)

add_library(arcsym_cell_file STATIC src/cell_file.cpp)
target_link_libraries(arcsym_cell_file PUBLIC arcsym_cell
                      PRIVATE $<BUILD_INTERFACE:arcsym_toml> $<BUILD_INTERFACE:arcsym_rt_rules>)
