# `cpack` (in the release build directory): a Debian package of everything `cmake --install`
# puts in place (host programs, libraries, headers, CMake and pkg-config files, cells), for /usr.
# Its run-time dependencies come from dpkg-shlibdeps; libeigen3-dev is what the installed
# headers and the CMake package need.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME arcsym)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "arcsym")
set(CPACK_PACKAGE_CONTACT "arcsym maintainers <maintainers@arcsym.invalid>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "controller for six-axis arc-welding robots: weldctl, weldpath, drive tools and the library")
set(CPACK_PACKAGE_DESCRIPTION
    "A deterministic, allocation-free, exception-free C++ controller that spends the welding torch's symmetry on joint-limit avoidance. Host tools (weldpath, puma-drives, drive-master, arcsym-fw), the weldctl firmware, the static libraries with their headers, CMake package and pkg-config file, and the shipped robot cells.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_PACKAGE_DIRECTORY ${CMAKE_BINARY_DIR}/package)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION devel)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libeigen3-dev (>= 3.4)")
set(CPACK_STRIP_FILES ON)
include(CPack)
