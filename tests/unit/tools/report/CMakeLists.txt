# tools/report/render.py (tools/arcsym report): sample measurements rendered and checked.
add_test(NAME report.render COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/render_test.sh
                                    ${PROJECT_SOURCE_DIR}/tools/report/render.py)
set_tests_properties(report.render PROPERTIES LABELS unit)
