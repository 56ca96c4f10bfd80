# Boost.Test unit tests
slurry_unit_test(test_kernels test_kernels.cpp LIBS slurry_core)
slurry_unit_test(test_neighbours test_neighbours.cpp LIBS slurry_core)
slurry_unit_test(test_operators test_operators.cpp LIBS slurry_core)
slurry_unit_test(test_fluid test_fluid.cpp LIBS slurry_core)
slurry_unit_test(test_bodies test_bodies.cpp LIBS slurry_core)
slurry_unit_test(test_reference test_reference.cpp LIBS slurry_reference OpenMP::OpenMP_CXX)
slurry_unit_test(test_placement test_placement.cpp LIBS slurry_core)
slurry_unit_test(test_checkpoint test_checkpoint.cpp LIBS slurry_core)
