# CCM_SANITIZE=ON: the whole project (libraries, tools, tests, benchmarks) built with
# AddressSanitizer (+ LeakSanitizer) and UndefinedBehaviorSanitizer. `make test-sanitize`
# configures such a build in build-sanitize/ and runs every test on it.
#
# -O1 -g1 instead of Release's -O3: the sanitizers' checks survive, line numbers in the stack
# traces, and CGAL's translation units compile in reasonable time. NDEBUG stays defined, so
# the code checked is the code that ships (our sources have no assert(); CGAL's and Eigen's
# assertions stay off as in Release). -fno-sanitize-recover=undefined makes every UBSan
# finding abort the process, as ASan already does, so a finding fails its test.
# float-cast-overflow (not part of GCC's `undefined`): a NaN or out-of-range double converted
# to an integer, e.g. a count or an index computed from bad input, is undefined behaviour too.
option(CCM_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

if(CCM_SANITIZE)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    message(FATAL_ERROR "CCM_SANITIZE needs GCC or Clang (got ${CMAKE_CXX_COMPILER_ID})")
  endif()
  # -Wno-maybe-uninitialized: with the sanitizers' instrumentation at -O1, GCC 12 warns inside
  # libstdc++'s std::regex/std::function and OpenMesh's (deliberately) uninitialised VectorT;
  # false positives it does not give in the normal Release build, which keeps the warning.
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow
                      -fno-sanitize-recover=undefined,float-cast-overflow
                      -fno-omit-frame-pointer -Wno-maybe-uninitialized)
  set(CMAKE_CXX_FLAGS_RELEASE "-O1 -g1 -DNDEBUG")
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)

  # The run-time options every test gets (ctest includes this file before it runs anything;
  # see cmake/sanitizers/ctest_environment.cmake.in): any finding fails the test, with a
  # stack trace; the suppression files list the third-party findings that are not ours.
  # A finding exits with this status, which no ccm-suite outcome uses (exit_codes.hpp), so a
  # test that checks a child's exit status cannot mistake a finding for an expected failure.
  set(CCM_SANITIZER_EXIT_CODE 86)
  set(CCM_SANITIZER_SUPPRESSIONS_DIR ${PROJECT_SOURCE_DIR}/cmake/sanitizers)
  configure_file(${PROJECT_SOURCE_DIR}/cmake/sanitizers/ctest_environment.cmake.in
                 ${PROJECT_BINARY_DIR}/ccm_sanitizer_environment.cmake @ONLY)
  set_property(DIRECTORY ${PROJECT_SOURCE_DIR} APPEND PROPERTY TEST_INCLUDE_FILES
               ${PROJECT_BINARY_DIR}/ccm_sanitizer_environment.cmake)
endif()
