# libFuzzer targets, one per input path of the suite (see docs/fuzzing.md), and the tool that
# writes their seed corpora from the suite's own generated scenes. Built only with
# CCM_BUILD_FUZZERS=ON; `make fuzz` (scripts/run-fuzz.sh) builds and runs them.
function(ccm_fuzz_target name)
  add_executable(${name} ${name}.cpp)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE ${ARGN})
  ccm_target_defaults(${name})
endfunction()

# (a) meshes through OpenMesh (OBJ, PLY, OFF, STL) and (b) rigs through Assimp: the kernel.
ccm_fuzz_target(fuzz_mesh_io ccm_kernel OpenMeshCore)
ccm_fuzz_target(fuzz_rig_import ccm_kernel)

# (c) scenario files: scenario.cpp and the little it uses, not the reports library
# (which would pull CGAL, Embree and OpenImageIO into this build). toml++ is compiled header-only here, so that its
# parser is instrumented too and the fuzzer learns TOML's grammar from coverage.
set(generated_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
include(${PROJECT_SOURCE_DIR}/cmake/CcmEmbeddedTexts.cmake)
ccm_generate_embedded_texts(${generated_dir})
# The sources scenario.cpp needs; a link error here means it gained a dependency.
add_library(ccm_fuzz_scenario_parser STATIC ${PROJECT_SOURCE_DIR}/reports/src/scenario.cpp
  ${PROJECT_SOURCE_DIR}/reports/src/scenario_scenes.cpp
  ${PROJECT_SOURCE_DIR}/reports/src/scenario_settings.cpp
  ${PROJECT_SOURCE_DIR}/reports/src/scenario_checks.cpp
  ${PROJECT_SOURCE_DIR}/reports/src/scenario_tolerances.cpp
  ${PROJECT_SOURCE_DIR}/reports/src/method_table.cpp
  ${PROJECT_SOURCE_DIR}/reports/src/rig_library.cpp
  ${PROJECT_SOURCE_DIR}/reports/src/toml_text_check.cpp
  ${PROJECT_SOURCE_DIR}/reports/src/run_memory_estimate.cpp)
target_include_directories(ccm_fuzz_scenario_parser
  PUBLIC ${PROJECT_SOURCE_DIR}/reports/include PRIVATE ${generated_dir})
# toml++'s internal assertions stay off, as in Debian's build of the library that the suite
# links: "[=" trips one (parse_key) although the parser then reports the error correctly.
# (A compile option: CMake drops function-style compile definitions.)
target_compile_definitions(ccm_fuzz_scenario_parser PRIVATE TOML_HEADER_ONLY=1)
target_compile_options(ccm_fuzz_scenario_parser PRIVATE "-DTOML_ASSERT(expr)=static_assert(true)")
target_link_libraries(ccm_fuzz_scenario_parser PUBLIC ccm_kernel PRIVATE fmt::fmt)
ccm_target_defaults(ccm_fuzz_scenario_parser)
ccm_fuzz_target(fuzz_scenario ccm_fuzz_scenario_parser)

# Seeds: the generated cylinder and arm in every mesh and rig format, with the selector byte
# the targets expect; scenarios are copied by scripts/run-fuzz.sh.
add_executable(ccm-fuzz-seeds make_seed_corpus.cpp)
target_link_libraries(ccm-fuzz-seeds PRIVATE ccm_kernel)
ccm_target_defaults(ccm-fuzz-seeds)
