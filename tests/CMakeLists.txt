# Two tiers (CTest labels): "ci" runs in CI (fast unit and physics checks with
# hard tolerances); "long" are verification runs that CI does not run.

# slurry_unit_test(NAME SOURCES... [LIBS libs...] [LABELS labels...])
function(slurry_unit_test name)
  cmake_parse_arguments(T "" "" "LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_compile_definitions(${name} PRIVATE BOOST_TEST_DYN_LINK)
  target_link_libraries(${name} PRIVATE ${T_LIBS} Boost::unit_test_framework)
  add_test(NAME ${name} COMMAND ${name} --log_level=message)
  if(NOT T_LABELS)
    set(T_LABELS ci)
  endif()
  set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}")
endfunction()

set(SLURRY_LUA_TEST_RUNNER ${CMAKE_CURRENT_SOURCE_DIR}/lua/run_lua_test.cmake)
# Lua scripts run by `slurry run` in batch mode, judged by exit code.
# slurry_lua_test(NAME SCRIPT [ARGS args...] [EXPECT_ERROR regex] [LABELS labels...])
function(slurry_lua_test name script)
  cmake_parse_arguments(T "" "EXPECT_ERROR;CHECK_SUMMARY" "ARGS;LABELS" ${ARGN})
  if(NOT T_LABELS)
    set(T_LABELS ci)
  endif()
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND}
      -DSLURRY=$<TARGET_FILE:slurry>
      -DSCRIPT=${script}
      "-DARGS=${T_ARGS}"
      "-DEXPECT_ERROR=${T_EXPECT_ERROR}"
      "-DCHECK_SUMMARY=${T_CHECK_SUMMARY}"
      -DOUT=${CMAKE_CURRENT_BINARY_DIR}/lua_out/${name}
      -P ${SLURRY_LUA_TEST_RUNNER}
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}")
endfunction()

add_subdirectory(unit)
add_subdirectory(lua)
add_subdirectory(io)

# The option reference is generated from the declarations the validation uses.
add_test(NAME options_doc
  COMMAND ${CMAKE_COMMAND} -DSLURRY=$<TARGET_FILE:slurry> -DDOC=${CMAKE_SOURCE_DIR}/docs/options.md
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/options.md -P ${CMAKE_CURRENT_SOURCE_DIR}/check_options_doc.cmake)
set_tests_properties(options_doc PROPERTIES LABELS ci)
