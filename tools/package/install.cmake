# `cmake --install`: the libraries an integrator links, their headers, the host programs and the
# shipped cells, in the GNU places (GNUInstallDirs); an exported CMake package
# (find_package(arcsym CONFIG) gives arcsym::kinematics, arcsym::hal, arcsym::cell,
# arcsym::cell_file, arcsym::firmware, arcsym::firmware_config, arcsym::firmware_intake) and a pkg-config file (arcsym.pc).
# Included by the top-level CMakeLists.txt once every target exists; examples/ consumes the result.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# The core, the HAL, the cell (model, derivations, file reader) and the firmware pieces that stand
# alone: the weld controller and supervisor, the weldctl.toml reader, the path intake (protocol
# codec, validator, TCP server).
set(arcsym_installed_libraries arcsym_kinematics arcsym_hal arcsym_cell arcsym_cell_file
    arcsym_firmware arcsym_firmware_config arcsym_firmware_intake)
foreach(lib IN LISTS arcsym_installed_libraries)
  string(REGEX REPLACE "^arcsym_" "" export_name ${lib})
  set_target_properties(${lib} PROPERTIES EXPORT_NAME ${export_name})
endforeach()
install(TARGETS ${arcsym_installed_libraries} EXPORT arcsymTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# Public headers. Those of the weldctl program's own parts (its cycle loop, real-time set-up and
# application) stay out: their code is in no installed library.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/kinematics/include/ ${PROJECT_SOURCE_DIR}/hal/include/
                  ${PROJECT_SOURCE_DIR}/firmware/cell/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/firmware/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        PATTERN cycle_loop.hpp EXCLUDE PATTERN realtime_setup.hpp EXCLUDE
        PATTERN weldctl_app.hpp EXCLUDE)

set(arcsym_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/arcsym)
install(EXPORT arcsymTargets NAMESPACE arcsym:: DESTINATION ${arcsym_cmake_dir})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/arcsymConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/package/arcsymConfig.cmake
                              INSTALL_DESTINATION ${arcsym_cmake_dir})
# 0.x: a minor version may change the API, so only the same minor version is compatible.
write_basic_package_version_file(${CMAKE_BINARY_DIR}/package/arcsymConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/package/arcsymConfig.cmake
              ${CMAKE_BINARY_DIR}/package/arcsymConfigVersion.cmake
        DESTINATION ${arcsym_cmake_dir})

# arcsym.pc finds its prefix from where it lies (${pcfiledir}), so a staged or relocated install
# works as well as /usr.
file(RELATIVE_PATH ARCSYM_PC_TO_PREFIX /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
string(REGEX REPLACE "/$" "" ARCSYM_PC_TO_PREFIX "${ARCSYM_PC_TO_PREFIX}")
# Static archives: the ones that use others come first.
list(REVERSE arcsym_installed_libraries)
string(REPLACE ";" " -l" ARCSYM_PC_LIBS "-l${arcsym_installed_libraries}")
configure_file(${CMAKE_CURRENT_LIST_DIR}/arcsym.pc.in ${CMAKE_BINARY_DIR}/package/arcsym.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/package/arcsym.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# The host programs: the host tool, the drive emulator, the stand-alone CANopen master, the
# firmware (which runs on a host too, with --sim or on a host's CAN interface) and the update tool.
foreach(program weldpath puma-drives drive-master weldctl arcsym-fw)
  if(TARGET ${program})
    install(TARGETS ${program} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endforeach()

# The shipped cells (with their URDFs and placements) and the example weldctl.toml.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/firmware/cells/ DESTINATION ${CMAKE_INSTALL_DATADIR}/arcsym/cells)
install(FILES ${PROJECT_SOURCE_DIR}/firmware/config/weldctl.toml
        DESTINATION ${CMAKE_INSTALL_DATADIR}/arcsym/config)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

include(${CMAKE_CURRENT_LIST_DIR}/cpack.cmake)
