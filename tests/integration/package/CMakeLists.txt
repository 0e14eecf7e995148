# The installed package as its users get it (label "package"; host only, no target):
#   package.examples  `cmake --install` into a staged prefix under the build tree, then examples/
#                     built against it with find_package(arcsym CONFIG) and run, and one example
#                     built again with nothing but `pkg-config arcsym`
#   package.deb       `cpack` makes the Debian package; unpacked (dpkg -x), its weldpath runs
# Sanitizer builds are left out: their archives need the sanitizer runtimes an integrator lacks.
if(NOT ARCSYM_SANITIZE)
  add_test(NAME package.examples
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/examples_case.sh ${PROJECT_SOURCE_DIR}
                   ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/examples)
  add_test(NAME package.deb
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deb_case.sh ${CMAKE_BINARY_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/deb)
  set_tests_properties(package.examples package.deb PROPERTIES LABELS package TIMEOUT 300)
endif()
