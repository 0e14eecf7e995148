# The intake protocol's codec on hand-built frames, good and corrupt; its authentication,
# checked against OpenSSL's libcrypto (the oracle; the intake itself does not link it).
find_library(ARCSYM_CRYPTO_ORACLE NAMES libcrypto.a crypto REQUIRED)
add_executable(protocol_tests protocol_frame_test.cpp protocol_messages_test.cpp
                              protocol_auth_test.cpp)
target_link_libraries(protocol_tests PRIVATE arcsym_firmware_intake GTest::gtest_main
                      ${ARCSYM_CRYPTO_ORACLE} ${CMAKE_DL_LIBS} Threads::Threads arcsym_warnings)
gtest_discover_tests(protocol_tests PROPERTIES LABELS unit)
