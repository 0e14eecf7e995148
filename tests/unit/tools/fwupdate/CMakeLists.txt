# Unit tests of tools/fwupdate: the boot record and its A/B policy, manifests, signed bundles,
# and deploy's refusals on small disk files in a temporary directory (no qemu).
if(TARGET arcsym_fwupdate)
  add_executable(fwupdate_tests boot_record_test.cpp boot_policy_test.cpp manifest_test.cpp
                                bundle_test.cpp deploy_test.cpp install_protocol_test.cpp
                                grub_env_test.cpp rauc_install_test.cpp)
  target_link_libraries(fwupdate_tests PRIVATE arcsym_fwupdate GTest::gtest_main arcsym_warnings)
  gtest_discover_tests(fwupdate_tests PROPERTIES LABELS "unit;fwupdate")
endif()
