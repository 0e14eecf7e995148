# The API reference (docs/Doxyfile.in over the public headers) into <build>/docs/api/html:
# `cmake --build --preset release --target api-docs`, or `tools/arcsym docs`. The test docs.api
# runs the same build, so an undocumented public member or a broken doc comment fails the suite.
find_program(ARCSYM_DOXYGEN doxygen)
if(NOT ARCSYM_DOXYGEN)
  message(STATUS "doxygen not found: no api-docs target (tools/arcsym setup installs it)")
  return()
endif()
set(ARCSYM_API_DIR ${CMAKE_CURRENT_BINARY_DIR}/api)
configure_file(Doxyfile.in ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile @ONLY)
add_custom_target(api-docs COMMAND ${ARCSYM_DOXYGEN} ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile
                  COMMENT "API reference: ${ARCSYM_API_DIR}/html/index.html" VERBATIM)
if(ARCSYM_BUILD_TESTS AND NOT ARCSYM_SANITIZE)
  add_test(NAME docs.api COMMAND ${ARCSYM_DOXYGEN} ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile)
  set_tests_properties(docs.api PROPERTIES LABELS docs)
endif()
