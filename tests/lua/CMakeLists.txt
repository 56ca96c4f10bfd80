# Lua API tests: scripts run by `slurry run` in batch mode, judged by exit code
# and, for the error cases, by a `file:line:` message on stderr.
set(D ${CMAKE_CURRENT_SOURCE_DIR})
slurry_lua_test(lua_syntax_error ${D}/syntax_error.lua EXPECT_ERROR "syntax_error.lua:3: unexpected symbol")
slurry_lua_test(lua_runtime_error ${D}/runtime_error.lua EXPECT_ERROR "runtime_error.lua:3: attempt to index a nil value")
slurry_lua_test(lua_unknown_key ${D}/unknown_key.lua
  EXPECT_ERROR "unknown_key.lua:2: unknown key 'viscosty' in scene.fluid \\(did you mean 'viscosity'\\?\\)")
slurry_lua_test(lua_bad_value ${D}/bad_value.lua EXPECT_ERROR "bad_value.lua:2: scene.dim must be 2 or 3, got 4")
slurry_lua_test(lua_callback_error ${D}/callback_error.lua EXPECT_ERROR "callback_error.lua:4: deliberate failure")
slurry_lua_test(lua_undeclared_parameter ${D}/params.lua ARGS hh=3
  EXPECT_ERROR "parameter 'hh' given on the command line is not declared.*did you mean 'h'.*declared parameters: h n label flag")
slurry_lua_test(lua_bad_parameter_value ${D}/params.lua ARGS n=abc
  EXPECT_ERROR "params.lua:3: command-line parameter n=abc: not a number")
slurry_lua_test(lua_param_overrides ${D}/params.lua ARGS h=2.5e-4 n=7 label=abc flag=true
  CHECK_SUMMARY ${D}/check_params_summary.lua)
