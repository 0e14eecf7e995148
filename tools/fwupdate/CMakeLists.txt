# fwupdate: flash-style updates of the Linux target. Two programs share the core:
#   arcsym-fw      host: keys, bundles (libarchive tar), disks, deploy (to a disk file or to a
#                  running target)
#   arcsym-bootctl target: marks the booted slot good or bad, verifies a slot, receives a RAUC
#                  bundle over TCP for RAUC, and is RAUC's install handler (static)
# Host tool code (exceptions allowed, as in weldpath); nothing here runs in the control cycle.
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(LibArchive REQUIRED)
# CRC-32 (zlib) and SHA-256/Ed25519 (OpenSSL's libcrypto), linked statically so that
# arcsym-bootctl can be; the host program links the same archives.
find_library(ARCSYM_ZLIB_STATIC NAMES libz.a REQUIRED)
find_library(ARCSYM_CRYPTO_STATIC NAMES libcrypto.a REQUIRED)

# The record, the A/B policy, the disk, manifests, hashes and signatures, the slot writer.
add_library(arcsym_fwcore STATIC src/boot_record.cpp src/boot_policy.cpp src/disk.cpp
                                 src/manifest.cpp src/crypto.cpp src/progress.cpp
                                 src/slot_writer.cpp src/install_protocol.cpp
                                 src/grub_env.cpp src/slot_check.cpp src/rauc_install.cpp)
target_include_directories(arcsym_fwcore PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(arcsym_fwcore PUBLIC ${ARCSYM_CRYPTO_STATIC} ${ARCSYM_ZLIB_STATIC}
                      Threads::Threads ${CMAKE_DL_LIBS} PRIVATE arcsym_warnings)

# Bundles (tar through libarchive) and the host-side commands.
add_library(arcsym_fwupdate STATIC src/bundle.cpp src/deploy.cpp src/install_client.cpp)
target_link_libraries(arcsym_fwupdate PUBLIC arcsym_fwcore LibArchive::LibArchive
                      PRIVATE arcsym_warnings)

add_executable(arcsym-fw src/fw_main.cpp)
target_link_libraries(arcsym-fw PRIVATE arcsym_fwupdate CLI11::CLI11 arcsym_warnings)

add_executable(arcsym-bootctl src/bootctl_main.cpp src/install_server.cpp)
target_link_libraries(arcsym-bootctl PRIVATE arcsym_fwcore arcsym_warnings)
if(NOT ARCSYM_SANITIZE)
  arcsym_target_binary(arcsym-bootctl)
endif()
