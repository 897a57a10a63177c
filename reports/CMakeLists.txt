# reports: scenario files, running the matrix, report.json / index.html / junit.xml, baseline
# compare, and the ccm-suite command line (app/main.cpp is only a thin main).
ccm_folder_library(ccm_reports)
target_link_libraries(ccm_reports
  PUBLIC ccm_kernel
  PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt tomlplusplus::tomlplusplus
          TBB::tbb assimp::assimp)

# The parts the reports call: the validators (metrics, ARAP reference shapes) and the
# renderers (pictures, contact sheets, image comparison).
target_link_libraries(ccm_reports PUBLIC ccm_validators ccm_renderers)

# The built-in default scenario is a real file shipped with the suite, and also compiled into
# the binary so `ccm-suite run --print-default` works from anywhere (with the report schema
# and the git revision).
include(${PROJECT_SOURCE_DIR}/cmake/CcmEmbeddedTexts.cmake)
set(generated_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
ccm_generate_embedded_texts(${generated_dir})
target_include_directories(ccm_reports PRIVATE ${generated_dir})
target_compile_definitions(ccm_reports PRIVATE
  CCM_SUITE_VERSION="${PROJECT_VERSION}"
  CCM_COMPILER_DESCRIPTION="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")

add_executable(ccm-suite app/main.cpp)
target_link_libraries(ccm-suite PRIVATE ccm_reports)
ccm_target_defaults(ccm-suite)
