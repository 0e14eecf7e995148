# firmware/: the weld controller, its configuration and cell files, the arc sequence and the
# cycle loop here; the path intake and its protocol in the folders below.
file(GLOB firmware_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
# The tests run the real cycle loop on a failing transport (arcsym_firmware_cycle; the heap
# counter it reads is defined in weld_controller_test.cpp); firmware_equals_core_test feeds the
# cycle what the intake's validator hands it.
add_executable(firmware_tests ${firmware_test_sources})
target_link_libraries(firmware_tests PRIVATE arcsym_firmware_config arcsym_firmware_intake
                      arcsym_firmware_cycle GTest::gtest_main arcsym_warnings)
target_include_directories(firmware_tests PRIVATE ${ARCSYM_TEST_RIGS})
# GCC 12 warns maybe-uninitialized on the std::string of a default-argument WeldctlConfig that
# the rig copies and destroys (GCC bug 105562, a false positive of its inlined libstdc++ string).
set_source_files_properties(weld_controller_test.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
# The configuration tests read the shipped cells.
target_compile_definitions(firmware_tests PRIVATE ARCSYM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(firmware_tests PROPERTIES LABELS unit)

# weldctl's start-up verdicts on the command line (--check-config, exit 3 for an overloaded bus).
if(TARGET weldctl)
  add_test(NAME firmware.weldctl_cli
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/weldctl_cli_test.sh $<TARGET_FILE:weldctl>
                   ${CMAKE_CURRENT_BINARY_DIR}/weldctl_cli)
  set_tests_properties(firmware.weldctl_cli PROPERTIES LABELS unit)
endif()

arcsym_add_subdirs(${CMAKE_CURRENT_SOURCE_DIR})
