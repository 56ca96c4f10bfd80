# Benchmarks print figures; they are not tests (build: cmake --build build --target bench_sph).
add_executable(bench_sph EXCLUDE_FROM_ALL bench_sph.cpp)
target_link_libraries(bench_sph PRIVATE slurry_core)
set_target_properties(bench_sph PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
