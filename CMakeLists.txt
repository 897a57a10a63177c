cmake_minimum_required(VERSION 3.25)
project(ccm_suite VERSION 0.1.0 LANGUAGES CXX)

# Release by default: users run reports and benchmarks, not debuggers.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

include(cmake/CcmTargetDefaults.cmake)
include(cmake/CcmDependencies.cmake)
include(cmake/CcmSanitizers.cmake)

# libFuzzer targets (fuzz/, `make fuzz`): a separate clang build of the kernel and the
# scenario parser only, instrumented for coverage, ASan and UBSan; no tests, no reports.
option(CCM_BUILD_FUZZERS "Build only the kernel and the libFuzzer targets of fuzz/ (clang)" OFF)
if(CCM_BUILD_FUZZERS)
  include(cmake/CcmFuzzing.cmake)
  add_subdirectory(kernel)
  add_subdirectory(fuzz)
  return()
endif()

enable_testing()

add_subdirectory(kernel)
add_subdirectory(validators)
add_subdirectory(renderers)
add_subdirectory(reports)
add_subdirectory(bench)
add_subdirectory(tests)
