cmake_minimum_required(VERSION 3.25)
project(arcsym VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(ARCSYM_BUILD_TESTS "Build the unit and integration tests" ON)
option(ARCSYM_BUILD_BENCH "Build the benchmarks" ON)
option(ARCSYM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ARCSYM_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang; with ARCSYM_SANITIZE)" OFF)

# Warnings and deterministic floating point for every project target.
add_library(arcsym_warnings INTERFACE)
target_compile_options(arcsym_warnings INTERFACE -Wall -Wextra -Werror -ffp-contract=off -fno-fast-math)

# The real-time rules (kinematics/, hal/, firmware/): no exceptions, no RTTI.
add_library(arcsym_rt_rules INTERFACE)
target_compile_options(arcsym_rt_rules INTERFACE -fno-exceptions -fno-rtti)
target_link_libraries(arcsym_rt_rules INTERFACE arcsym_warnings)

# Paths of this checkout never reach a binary (__FILE__ in assert and OpenSSL macros, debug
# info): the same source builds the same bytes wherever it is cloned, which reproducible
# release bundles rely on.
add_compile_options(-ffile-prefix-map=${CMAKE_SOURCE_DIR}/=)

if(ARCSYM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
# libFuzzer's coverage instrumentation on every library the harnesses link; the harness
# executables add -fsanitize=fuzzer themselves (tests/fuzz/CMakeLists.txt).
if(ARCSYM_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# Programs that run on the Linux target are linked statically (the image carries no C library)
# and listed in <build>/target-manifest.txt, which `tools/arcsym target-image` copies into /bin.
define_property(GLOBAL PROPERTY ARCSYM_TARGET_BINARIES BRIEF_DOCS "programs for the target image")
# Sanitizer builds cannot link statically: there the programs stay host programs.
function(arcsym_target_binary tgt)
  if(ARCSYM_SANITIZE)
    return()
  endif()
  # -s: the image carries no debugger; symbol tables would only make it bigger (~20 %).
  target_link_options(${tgt} PRIVATE -static -s)
  set_property(GLOBAL APPEND PROPERTY ARCSYM_TARGET_BINARIES "$<TARGET_FILE:${tgt}>")
endfunction()

enable_testing()

add_subdirectory(kinematics)
foreach(dir hal firmware tools docs)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
if(ARCSYM_BUILD_TESTS OR ARCSYM_BUILD_BENCH)
  add_subdirectory(tests)
endif()
if(ARCSYM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# cmake --install and cpack (tools/package/).
include(tools/package/install.cmake)

get_property(arcsym_target_binaries GLOBAL PROPERTY ARCSYM_TARGET_BINARIES)
list(JOIN arcsym_target_binaries "\n" arcsym_target_manifest)
file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/target-manifest.txt CONTENT "${arcsym_target_manifest}\n")
