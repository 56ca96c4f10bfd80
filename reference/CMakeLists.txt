# Theory the simulations are judged by: Jeffery orbits (SUNDIALS), Batchelor, fits (GSL).
add_library(slurry_reference STATIC
  src/placeholder.cpp)
target_include_directories(slurry_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(slurry_reference PUBLIC SUNDIALS::cvode SUNDIALS::nvecserial GSL::gsl)
