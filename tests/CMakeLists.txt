# tests/unit/<module> (kinematics, hal, firmware, tools/<tool>, faults), tests/integration/<area>,
# tests/bench: each folder owns its CMakeLists.txt and adds the folders below it.
find_package(GTest REQUIRED)
include(GoogleTest)

function(arcsym_add_subdirs base)
  file(GLOB dirs LIST_DIRECTORIES true ${base}/*)
  foreach(dir ${dirs})
    if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
      add_subdirectory(${dir})
    endif()
  endforeach()
endfunction()

# Test rigs more than one area runs (a fake cycle behind the intake, the firmware on sim drives):
# an include directory of headers, in each test target that uses them.
set(ARCSYM_TEST_RIGS ${CMAKE_CURRENT_SOURCE_DIR}/unit/rigs)

if(ARCSYM_BUILD_TESTS)
  # The heap counter of the no-heap tests: an object library, so that its replacements of the
  # allocation functions are always linked, never left out of an archive.
  add_library(arcsym_test_heap_counter OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/unit/rigs/heap_counter.cpp)
  # The replacements pair operator new with free on purpose.
  target_compile_options(arcsym_test_heap_counter PRIVATE -Wno-mismatched-new-delete)
  target_include_directories(arcsym_test_heap_counter INTERFACE ${ARCSYM_TEST_RIGS})
  target_link_libraries(arcsym_test_heap_counter PRIVATE arcsym_warnings)
endif()

if(ARCSYM_BUILD_TESTS)
  # arcsym_add_target_test() for every area's target tests, whatever order the areas come in.
  include(${CMAKE_CURRENT_SOURCE_DIR}/integration/target/target_test.cmake)
  arcsym_add_subdirs(${CMAKE_CURRENT_SOURCE_DIR}/unit)
  arcsym_add_subdirs(${CMAKE_CURRENT_SOURCE_DIR}/integration)
endif()
if(ARCSYM_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

# arcsym_host_suite: what `ctest --preset debug` runs and nothing else (the sanitizer build is the
# slowest to compile; tools that only the target or the deploy tests run are left out of it).
# Every target the test areas define, and the programs their command-line tests drive.
if(ARCSYM_BUILD_TESTS)
  function(arcsym_collect_targets dir out)
    get_property(here DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
    get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
    foreach(sub ${subdirs})
      arcsym_collect_targets(${sub} below)
      list(APPEND here ${below})
    endforeach()
    set(${out} ${here} PARENT_SCOPE)
  endfunction()
  arcsym_collect_targets(${CMAKE_CURRENT_SOURCE_DIR} arcsym_test_targets)
  list(FILTER arcsym_test_targets EXCLUDE REGEX "^arcsym_bench")
  set(arcsym_cli_programs weldctl weldpath)
  foreach(tool puma-drives drive-master can-rtt)  # tools.bus_tools_cli drives them
    if(TARGET ${tool})
      list(APPEND arcsym_cli_programs ${tool})
    endif()
  endforeach()
  add_custom_target(arcsym_host_suite DEPENDS ${arcsym_test_targets} ${arcsym_cli_programs})
endif()
