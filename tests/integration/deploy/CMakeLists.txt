# Flash-style deploy to the Linux target (label "deploy"). A fixture makes a test key, an update
# CA with two signers and a foreign CA, and the bundles once (v1, v2, a v2 whose configuration
# names a missing CAN interface, a v2 that panics at boot, one that hangs, one for another
# target, an older one; RAUC bundles of each release, one signed by the rotated key, one
# under the foreign CA, one whose slot image is sealed by another key); each case then makes
# its own disk.
# The cases that boot also carry the label "target".
set(deploy_script ${CMAKE_CURRENT_SOURCE_DIR}/deploy_case.sh)
set(deploy_dir ${CMAKE_BINARY_DIR}/deploy-artifacts)

add_test(NAME deploy.bundles COMMAND bash ${deploy_script} ${PROJECT_SOURCE_DIR} ${deploy_dir} bundles)
set_tests_properties(deploy.bundles PROPERTIES LABELS deploy TIMEOUT 600
                     FIXTURES_SETUP arcsym_deploy_bundles FIXTURES_REQUIRED arcsym_target_image)

# Without a boot: the same source gives the same bundle; tampered and unfit bundles are refused
# before anything is written.
foreach(case reproducible tampered)
  add_test(NAME deploy.${case} COMMAND bash ${deploy_script} ${PROJECT_SOURCE_DIR} ${deploy_dir} ${case})
  set_tests_properties(deploy.${case} PROPERTIES LABELS deploy TIMEOUT 120
                       FIXTURES_REQUIRED arcsym_deploy_bundles)
endforeach()

# With boots of the target from its disk through OVMF and GRUB (~15 s to a healthy system idle
# here under TCG, more under load). Never two of these at once: the health check's
# self-test is a real-time run that a doubly loaded TCG host can stall into a fault.
foreach(case good_update power_cut health_rollback corrupted_slot boot_count boot_hang
             live_update rauc_power_cut)
  add_test(NAME deploy.${case} COMMAND bash ${deploy_script} ${PROJECT_SOURCE_DIR} ${deploy_dir} ${case})
  set_tests_properties(deploy.${case} PROPERTIES LABELS "deploy;target" TIMEOUT 600
                       FIXTURES_REQUIRED "arcsym_deploy_bundles;arcsym_target_image"
                       RESOURCE_LOCK arcsym_deploy_qemu)
endforeach()
