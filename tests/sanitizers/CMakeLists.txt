# Only in CCM_SANITIZE builds: proof that the sanitizers are compiled in and that ctest's
# run-time options (cmake/sanitizers/ctest_environment.cmake.in) turn every finding into a
# failed test with the sanitizers' exit code, while a clean program still passes.
add_executable(ccm-sanitizer-self-check sanitizer_self_check.cpp)
ccm_target_defaults(ccm-sanitizer-self-check)

add_test(NAME sanitizer_self_check.clean COMMAND ccm-sanitizer-self-check clean)

# kind: the argument, and the text the report must contain.
set(findings
  "heap-buffer-overflow|AddressSanitizer: heap-buffer-overflow"
  "heap-use-after-free|AddressSanitizer: heap-use-after-free"
  "leak|LeakSanitizer: detected memory leaks"
  "signed-integer-overflow|runtime error: signed integer overflow"
  "misaligned|runtime error: load of misaligned address"
  "out-of-bounds|runtime error: index 8 out of bounds"
  "nan-to-int|is outside the range of representable values of type 'int'")
foreach(finding IN LISTS findings)
  string(REPLACE "|" ";" parts "${finding}")
  list(GET parts 0 kind)
  list(GET parts 1 message)
  add_test(NAME sanitizer_self_check.${kind}
    COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:ccm-sanitizer-self-check> -DKIND=${kind}
            "-DMESSAGE=${message}" -DEXIT_CODE=${CCM_SANITIZER_EXIT_CODE}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_finding.cmake)
endforeach()
