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
# the binary so `ccm-suite run --print-default` works from anywhere.
set(default_scenario ${PROJECT_SOURCE_DIR}/scenarios/default.toml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${default_scenario}
  ${CMAKE_CURRENT_SOURCE_DIR}/schema/report.schema.json)
file(READ ${default_scenario} CCM_DEFAULT_SCENARIO_TEXT)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/schema/report.schema.json CCM_REPORT_SCHEMA_TEXT)

# The suite's version and git revision, fixed at configure time.
find_package(Git QUIET)
set(CCM_GIT_REVISION "unknown")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --tags
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE git_out
    RESULT_VARIABLE git_rc OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(git_rc EQUAL 0)
    set(CCM_GIT_REVISION "${git_out}")
  endif()
endif()
set(generated_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
configure_file(src/embedded_texts.hpp.in ${generated_dir}/ccm_reports_embedded_texts.hpp @ONLY)
target_include_directories(ccm_reports PRIVATE ${generated_dir})
target_compile_definitions(ccm_reports PRIVATE
  CCM_SUITE_VERSION="${PROJECT_VERSION}"
  CCM_COMPILER_DESCRIPTION="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")

add_executable(ccm-suite app/main.cpp)
target_link_libraries(ccm-suite PRIVATE ccm_reports)
ccm_target_defaults(ccm-suite)
