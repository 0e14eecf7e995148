# weldctl end to end on the Linux target, fed from the host by weldpath (label "target").
foreach(case weld reject kill)
  add_test(NAME weldctl.target.${case}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_case.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR} ${case})
  set_tests_properties(weldctl.target.${case} PROPERTIES LABELS "target;weldctl" TIMEOUT 400
                       FIXTURES_REQUIRED arcsym_target_image RUN_SERIAL TRUE)
endforeach()
