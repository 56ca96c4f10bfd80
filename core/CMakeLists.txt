# The SPH and rigid-body library. Dimension is a template parameter; the
# 2D and 3D instantiations are compiled here once.
add_library(slurry_core STATIC
  src/scene.cpp
  src/scene_bodies.cpp
  src/scene_imex.cpp
  src/body.cpp
  src/checkpoint.cpp
  src/vtk.cpp
  src/sample.cpp
  src/kernels.cpp)
target_include_directories(slurry_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(slurry_core PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
