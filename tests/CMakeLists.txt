# tests/unit/<area>, tests/integration/<area>, tests/bench: each area owns its CMakeLists.txt.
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

if(ARCSYM_BUILD_TESTS)
  # arcsym_add_target_test() for every area's target tests, whatever order the areas come in.
  include(${CMAKE_CURRENT_SOURCE_DIR}/integration/target/target_test.cmake)
  arcsym_add_subdirs(${CMAKE_CURRENT_SOURCE_DIR}/unit)
  arcsym_add_subdirs(${CMAKE_CURRENT_SOURCE_DIR}/integration)
endif()
if(ARCSYM_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
