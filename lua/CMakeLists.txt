# The Lua embedding and the `slurry` executable.
add_library(slurry_lua STATIC
  luax.cpp json.cpp options.cpp study.cpp bind_scene.cpp bind_reference.cpp bind_placement.cpp bind_grid.cpp run_control.cpp)
add_dependencies(slurry_lua slurry_revision)
target_include_directories(slurry_lua PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_compile_definitions(slurry_lua PRIVATE SLURRY_LUA_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(slurry_lua PUBLIC slurry_core slurry_reference PkgConfig::LUA OpenMP::OpenMP_CXX)

add_executable(slurry main.cpp)
target_link_libraries(slurry PRIVATE slurry_lua)
set_target_properties(slurry PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
