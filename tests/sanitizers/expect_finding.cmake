# cmake -DPROGRAM=... -DKIND=... -DMESSAGE=... -DEXIT_CODE=... -P expect_finding.cmake
# Passes only if PROGRAM KIND dies with the sanitizers' exit code and reports MESSAGE.
execute_process(COMMAND ${PROGRAM} ${KIND} RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT rc STREQUAL "${EXIT_CODE}")
  message(FATAL_ERROR "${KIND}: exit status '${rc}', expected ${EXIT_CODE}; stderr:\n${err}")
endif()
string(FIND "${err}" "${MESSAGE}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "${KIND}: no '${MESSAGE}' in stderr:\n${err}")
endif()
message(STATUS "${KIND}: caught (exit ${rc})")
