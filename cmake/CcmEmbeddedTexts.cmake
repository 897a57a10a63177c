# The texts compiled into the binaries (the default scenario, the report schema, the git
# revision) as one generated header, ccm_reports_embedded_texts.hpp in `out_dir`. Shared by
# reports/ and by the scenario fuzz target, which compiles scenario.cpp on its own.
function(ccm_generate_embedded_texts out_dir)
  set(default_scenario ${PROJECT_SOURCE_DIR}/scenarios/default.toml)
  set(report_schema ${PROJECT_SOURCE_DIR}/reports/schema/report.schema.json)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${default_scenario}
    ${report_schema})
  file(READ ${default_scenario} CCM_DEFAULT_SCENARIO_TEXT)
  file(READ ${report_schema} CCM_REPORT_SCHEMA_TEXT)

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
  configure_file(${PROJECT_SOURCE_DIR}/reports/src/embedded_texts.hpp.in
    ${out_dir}/ccm_reports_embedded_texts.hpp @ONLY)
endfunction()
