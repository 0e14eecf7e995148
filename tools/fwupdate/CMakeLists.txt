# fwupdate: flash-style updates of the Linux target (issue 7). Two programs share the record code:
#   arcsym-fw      host: keys, bundles (OpenSSL Ed25519, libarchive tar), disks, deploy, boot step
#   arcsym-bootctl target: marks the booted slot good or bad (static; zlib only, no cryptography)
# Host tool code (exceptions allowed, as in weldpath); nothing here runs in the control cycle.
find_package(CLI11 REQUIRED)
# The record's CRC-32 comes from zlib, linked statically so that arcsym-bootctl can be.
find_library(ARCSYM_ZLIB_STATIC NAMES libz.a REQUIRED)
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)
find_package(LibArchive REQUIRED)

add_library(arcsym_bootrecord STATIC src/boot_record.cpp src/boot_policy.cpp src/disk.cpp)
target_include_directories(arcsym_bootrecord PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(arcsym_bootrecord PUBLIC ${ARCSYM_ZLIB_STATIC} PRIVATE arcsym_warnings)

add_library(arcsym_fwupdate STATIC src/manifest.cpp src/crypto.cpp src/bundle.cpp src/progress.cpp
                                   src/deploy.cpp)
target_link_libraries(arcsym_fwupdate PUBLIC arcsym_bootrecord OpenSSL::Crypto LibArchive::LibArchive
                      PRIVATE arcsym_warnings)

add_executable(arcsym-fw src/fw_main.cpp)
target_link_libraries(arcsym-fw PRIVATE arcsym_fwupdate CLI11::CLI11 arcsym_warnings)

add_executable(arcsym-bootctl src/bootctl_main.cpp)
target_link_libraries(arcsym-bootctl PRIVATE arcsym_bootrecord arcsym_warnings)
if(NOT ARCSYM_SANITIZE)
  arcsym_target_binary(arcsym-bootctl)
endif()
