# arcsym_add_target_test(): a ctest test that boots the Linux target and runs a command in it.
#
# Any area's tests/integration/<area>/CMakeLists.txt may call it. Include this file once before
# the areas are added (tests/CMakeLists.txt does), or include it yourself: it is include-guarded.
#
#   arcsym_add_target_test(NAME <name>
#     COMMAND <program> [args...]     run inside the target (its /bin holds the target manifest's
#                                     programs, busybox and can-utils; vcan0 is up)
#     [TIMEOUT <s>]                   target-run --timeout, boot included (default 60)
#     [EXPECT_STATUS <n>]             the exit status that passes (default 0)
#     [EXPECT_OUTPUT <regex>]         grep -E regex that the command's output must match
#     [ARTIFACTS]                     mount an emptied host directory at /share ($ARCSYM_SHARE);
#                                     it is kept after the test: <build>/target-artifacts/<name>
#     [CHECK <host program> [args...]]  run on the host after the target passed, in the
#                                     artefact directory, with $ARCSYM_ARTIFACTS set
#     [FWD <hostport:guestport>...]   TCP forwards from 127.0.0.1 on the host into the target
#     [FILES <hostpath>[:<guestpath>]...]  copied into the target for the run (default
#                                     /files/<name>): guest scripts, configuration; give
#                                     absolute host paths (${CMAKE_CURRENT_SOURCE_DIR}/...)
#     [TARGET_RUN_ARGS <args>...]     more target-run options (e.g. --cpus 2)
#     [LABELS <label>...])            added to the label "target"
#
# COMMAND and CHECK arguments reach their programs verbatim (generator expressions allowed in
# CHECK). Each test is a generated script, <build>/target-tests/<name>.sh, that can be run by
# hand to reproduce it. Every target test depends on the fixture test "target.image", which
# builds the image once (the first build downloads the kernel package), so the tests' own
# timeouts only cover booting and running.
include_guard(GLOBAL)

set(ARCSYM_TARGET_TEST_DIR ${CMAKE_CURRENT_LIST_DIR})
get_filename_component(ARCSYM_TARGET_SOURCE_ROOT ${CMAKE_CURRENT_LIST_DIR}/../../.. ABSOLUTE)

# Quote one string as a POSIX shell word ('...' with ' written as '\''); empty gives ''.
function(_arcsym_shell_word out str)
  string(REPLACE "'" "'\\''" str "${str}")
  set(${out} "'${str}'" PARENT_SCOPE)
endfunction()

# The fixture: build (or find up to date) the target image before any target test runs.
add_test(NAME target.image COMMAND ${ARCSYM_TARGET_SOURCE_ROOT}/tools/arcsym target-image)
set_tests_properties(target.image PROPERTIES
  LABELS target FIXTURES_SETUP arcsym_target_image TIMEOUT 900)

function(arcsym_add_target_test)
  # Arguments are read one by one from ARGV<i>, not through cmake_parse_arguments: a CMake list
  # would split a shell script at its semicolons and drop empty arguments.
  set(keywords NAME COMMAND TIMEOUT EXPECT_STATUS EXPECT_OUTPUT ARTIFACTS CHECK FWD FILES
    TARGET_RUN_ARGS LABELS)
  set(T_TIMEOUT 60)
  set(T_EXPECT_STATUS 0)
  set(T_EXPECT_OUTPUT "")
  set(T_ARTIFACTS OFF)
  set(T_LABELS "")
  foreach(section COMMAND CHECK RUN)
    set(words_${section} "")
    set(count_${section} 0)
  endforeach()
  set(section "")
  math(EXPR last "${ARGC} - 1")
  foreach(i RANGE 0 ${last})
    set(arg "${ARGV${i}}")
    if(arg IN_LIST keywords)
      set(section ${arg})
      if(arg STREQUAL "ARTIFACTS")
        set(T_ARTIFACTS ON)
        set(section "")
      endif()
      continue()
    endif()
    if(section MATCHES "^(NAME|TIMEOUT|EXPECT_STATUS|EXPECT_OUTPUT)$")
      set(T_${section} "${arg}")
      set(section "")
    elseif(section MATCHES "^(COMMAND|CHECK)$")
      _arcsym_shell_word(word "${arg}")
      string(APPEND words_${section} " ${word}")
      math(EXPR count_${section} "${count_${section}} + 1")
    elseif(section MATCHES "^(FWD|FILES|TARGET_RUN_ARGS)$")
      if(section STREQUAL "FWD")
        string(APPEND words_RUN " '--fwd'")
        math(EXPR count_RUN "${count_RUN} + 1")
      elseif(section STREQUAL "FILES")
        string(APPEND words_RUN " '--file'")
        math(EXPR count_RUN "${count_RUN} + 1")
      endif()
      _arcsym_shell_word(word "${arg}")
      string(APPEND words_RUN " ${word}")
      math(EXPR count_RUN "${count_RUN} + 1")
    elseif(section STREQUAL "LABELS")
      list(APPEND T_LABELS "${arg}")
    else()
      message(FATAL_ERROR "arcsym_add_target_test: unexpected argument '${arg}'")
    endif()
  endforeach()
  if(NOT DEFINED T_NAME OR count_COMMAND EQUAL 0)
    message(FATAL_ERROR "arcsym_add_target_test: NAME and COMMAND are required")
  endif()
  if(NOT T_TIMEOUT MATCHES "^[1-9][0-9]*$" OR NOT T_EXPECT_STATUS MATCHES "^[0-9]+$")
    message(FATAL_ERROR "arcsym_add_target_test(${T_NAME}): TIMEOUT and EXPECT_STATUS are numbers")
  endif()
  string(PREPEND words_RUN " '--timeout' '${T_TIMEOUT}'")
  math(EXPR count_RUN "${count_RUN} + 2")

  set(artifacts "")
  if(T_ARTIFACTS)
    set(artifacts ${CMAKE_BINARY_DIR}/target-artifacts/${T_NAME})
  elseif(NOT count_CHECK EQUAL 0)
    message(FATAL_ERROR "arcsym_add_target_test(${T_NAME}): CHECK needs ARTIFACTS")
  endif()

  _arcsym_shell_word(regex_word "${T_EXPECT_OUTPUT}")
  _arcsym_shell_word(artifacts_word "${artifacts}")
  _arcsym_shell_word(lib_word "${ARCSYM_TARGET_TEST_DIR}/target-test-lib.sh")
  _arcsym_shell_word(root_word "${ARCSYM_TARGET_SOURCE_ROOT}")

  # Each argument list goes in as its length and then its words, so nothing in them can be
  # mistaken for a separator.
  set(script ${CMAKE_BINARY_DIR}/target-tests/${T_NAME}.sh)
  file(GENERATE OUTPUT ${script} CONTENT "#!/usr/bin/env bash
# Generated by arcsym_add_target_test(${T_NAME}); run it by hand to reproduce the test.
set -euo pipefail
source ${lib_word}
target_test_main ${root_word} ${T_EXPECT_STATUS} ${regex_word} ${artifacts_word} \\
  ${count_RUN}${words_RUN} \\
  ${count_COMMAND}${words_COMMAND} \\
  ${count_CHECK}${words_CHECK}
")

  add_test(NAME ${T_NAME} COMMAND bash ${script})
  set(T_LABELS_JOINED "")
  foreach(label IN LISTS T_LABELS)
    string(APPEND T_LABELS_JOINED ";${label}")
  endforeach()
  # ctest's limit is a backstop behind target-run's own timeout, which reports more clearly.
  math(EXPR ctest_timeout "${T_TIMEOUT} + 30")
  set_tests_properties(${T_NAME} PROPERTIES
    LABELS "target${T_LABELS_JOINED}" TIMEOUT ${ctest_timeout} FIXTURES_REQUIRED arcsym_target_image)
endfunction()
