# Settings of the fuzzing build (CCM_BUILD_FUZZERS=ON): everything compiled here carries
# libFuzzer's coverage instrumentation, AddressSanitizer and UndefinedBehaviorSanitizer; the
# Debian libraries (OpenMesh, Assimp, ...) are not instrumented, but ASan still sees their
# heap. A UBSan finding aborts, so libFuzzer records it as a crash instead of scrolling past.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "CCM_BUILD_FUZZERS needs clang (libFuzzer): configure with "
                      "-DCMAKE_CXX_COMPILER=clang++ (make fuzz does)")
endif()
set(ccm_sanitizers address,undefined)
add_compile_options(-fsanitize=fuzzer-no-link,${ccm_sanitizers} -fno-sanitize-recover=all
                    -fno-omit-frame-pointer -g)
add_link_options(-fsanitize=${ccm_sanitizers})
# Asserts stay on (no -DNDEBUG): an assertion that fires on an input is a finding.
set(CMAKE_CXX_FLAGS_RELEASE "-O2")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2")
