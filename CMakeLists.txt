cmake_minimum_required(VERSION 3.18)
project(slurry VERSION 0.1.0 LANGUAGES C CXX)

# slurry: SPH with rigid bodies made of SPH particles, driven by Lua studies.
# Layout (fixed by the design): core/ (SPH + rigid bodies), reference/ (theory),
# lua/ (embedding, the `slurry` executable), tests/, studies/, reports/.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SLURRY_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SLURRY_NATIVE "Optimise for the build machine's CPU (-march=native -ffp-contract=off)" OFF)

add_compile_options(-Wall -Wextra)
# No errno from the math functions and no floating-point traps (slurry reads
# neither): std::sqrt is then one instruction and the selects of the pair
# kernels' loops vectorise (kernels.hpp W_F). No value changes.
add_compile_options(-fno-math-errno -fno-trapping-math)
# No fused multiply-adds: GCC contracts a * b + c into one FMA by default
# once the target has them, in some loops and not others, so the
# vectorised kernel (W_F) stopped matching W and dWdr to the bit
# (test_neighbours). The baseline x86-64 target has none; this keeps a
# native build (SLURRY_NATIVE) and any ISA clone (isa.hpp) the same.
add_compile_options(-ffp-contract=off)
if(SLURRY_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SLURRY_NATIVE)
  # (-ffp-contract=off above.) A 2D Jeffery run's orientation.csv is
  # byte-identical to the default build's (its angle error equal to 1e-13:
  # Eigen's wider packets, chosen at compile time, sum some reductions in
  # another order; the default build's ISA clones keep SSE2's packets), and
  # bench_sph loses 3-8% of the FMA build's speed.
  add_compile_options(-march=native)
endif()

include(cmake/Dependencies.cmake)
include(cmake/GitRevision.cmake)

add_subdirectory(core)
add_subdirectory(reference)
add_subdirectory(lua)

enable_testing()
add_subdirectory(tests)
add_subdirectory(bench)
