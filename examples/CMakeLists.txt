# Programs an integrator writes against an installed arcsym, built outside arcsym's own build:
#   cmake -S examples -B build/examples -DCMAKE_PREFIX_PATH=<arcsym's install prefix>
#   cmake --build build/examples && build/examples/puma_cycle && build/examples/sim_bus
# The top-level CMakeLists.txt does not add this directory; `tools/arcsym test` builds it
# against a staged install (tests/integration/package/).
cmake_minimum_required(VERSION 3.25)
project(arcsym_examples LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(arcsym 0.1 CONFIG REQUIRED)

# The core alone: one's own control loop calling arcsym::control_cycle on the Puma model.
add_executable(puma_cycle puma_cycle.cpp)
target_link_libraries(puma_cycle PRIVATE arcsym::kinematics)

# The HAL: six simulated drives behind the DriveBus interface a real CANopen bus also has.
add_executable(sim_bus sim_bus.cpp)
target_link_libraries(sim_bus PRIVATE arcsym::hal)
