# Benchmarks (not tests): built with ARCSYM_BUILD_BENCH (release preset), run by `tools/arcsym bench`.
find_package(benchmark REQUIRED)
find_package(orocos_kdl REQUIRED)
find_package(nlohmann_json REQUIRED)

# One control cycle of the core against Orocos KDL's pinv_nso job, Eigen's COD / JacobiSVD
# pseudo-inverse and the core's own six-joint solve; all checked to agree before any timing.
add_executable(arcsym_bench_cycle bench_cycle.cpp cycle_before.cpp)
target_link_libraries(arcsym_bench_cycle PRIVATE arcsym_kinematics benchmark::benchmark
                                                 nlohmann_json::nlohmann_json arcsym_warnings)
target_include_directories(arcsym_bench_cycle SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(arcsym_bench_cycle PRIVATE ${orocos_kdl_LIBRARIES})

# Cycle timing: reads cyclictest's histogram/JSON and weldctl's --bench-cycle JSON from the same
# run and writes one comparison (JSON + gnuplot data).
add_executable(arcsym_bench_timing_report timing_report.cpp)
target_link_libraries(arcsym_bench_timing_report PRIVATE nlohmann_json::nlohmann_json arcsym_warnings)

# The SocketCAN round trip inside the target: reads can-rtt's samples and candump's logs of one
# boot (tools/can-rtt/guest/target-can.sh) and writes build/bench/target-can.json.
add_executable(arcsym_bench_can_report can_report.cpp)
target_link_libraries(arcsym_bench_can_report PRIVATE nlohmann_json::nlohmann_json arcsym_warnings)
