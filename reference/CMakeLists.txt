# Theory the simulations are judged by: Jeffery orbits (closed forms and
# SUNDIALS CVODE), dilute suspension viscosity, fits of measured series (GSL).
# Independent of the SPH core. See docs/reference.md.
add_library(slurry_reference STATIC
  src/jeffery.cpp
  src/orbit.cpp
  src/fit.cpp
  src/viscosity.cpp
  src/statistics.cpp)
target_include_directories(slurry_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(slurry_reference
  PUBLIC SUNDIALS::cvode SUNDIALS::nvecserial GSL::gsl
  PRIVATE OpenMP::OpenMP_CXX)
