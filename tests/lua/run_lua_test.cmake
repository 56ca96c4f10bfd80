# Runs one Lua test script with slurry and judges it:
# - without EXPECT_ERROR: exit code 0 passes;
# - with EXPECT_ERROR: the exit code must be non-zero and stderr must match the regex
#   (used for "file:line: message" checks).
# - CHECK_SUMMARY: a Lua script run afterwards with the run's summary.json path as `summary=`.
file(REMOVE_RECURSE ${OUT})
set(cmd ${SLURRY} run ${SCRIPT} --out ${OUT} --quiet ${ARGS})
execute_process(COMMAND ${cmd} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("exit code: ${rc}\nstdout:\n${out}\nstderr:\n${err}")
if(EXPECT_ERROR)
  if(rc EQUAL 0)
    message(FATAL_ERROR "expected a failure, got exit code 0")
  endif()
  if(NOT err MATCHES "${EXPECT_ERROR}")
    message(FATAL_ERROR "stderr does not match '${EXPECT_ERROR}'")
  endif()
  if(NOT EXISTS ${OUT}/summary.json AND NOT err MATCHES "usage|no such script")
    message(FATAL_ERROR "a failed run must still write summary.json")
  endif()
else()
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "exit code ${rc}")
  endif()
endif()
if(CHECK_SUMMARY)
  execute_process(COMMAND ${SLURRY} run ${CHECK_SUMMARY} summary=${OUT}/summary.json --out ${OUT}/check --quiet
                  RESULT_VARIABLE rc2 ERROR_VARIABLE err2)
  if(NOT rc2 EQUAL 0)
    message(FATAL_ERROR "summary check failed:\n${err2}")
  endif()
endif()
