# Every dependency is a Debian package; a missing one stops configuration with
# the name of the package to install (scripts/install-deps.sh installs them all).

function(slurry_missing what debian_package)
  message(FATAL_ERROR
    "slurry: ${what} not found. Install the Debian package '${debian_package}' "
    "(sudo apt-get install ${debian_package}), or run scripts/install-deps.sh.")
endfunction()

find_package(PkgConfig QUIET)
if(NOT PkgConfig_FOUND)
  slurry_missing("pkg-config" "pkg-config")
endif()

# Debian's lua5.4-c++ is Lua compiled as C++: a Lua error raised inside C++
# frames unwinds them as an exception instead of longjmp-ing over destructors.
pkg_check_modules(LUA IMPORTED_TARGET lua5.4-c++)
if(NOT LUA_FOUND)
  slurry_missing("Lua 5.4 (C++ build, pkg-config lua5.4-c++)" "liblua5.4-dev")
endif()

find_package(Eigen3 3.3 QUIET NO_MODULE)
if(NOT Eigen3_FOUND)
  slurry_missing("Eigen 3" "libeigen3-dev")
endif()

find_package(SUNDIALS QUIET COMPONENTS cvode arkode nvecserial)
if(NOT SUNDIALS_FOUND)
  slurry_missing("SUNDIALS (CVODE, ARKODE)" "libsundials-dev")
endif()

find_package(GSL QUIET)
if(NOT GSL_FOUND)
  slurry_missing("GSL" "libgsl-dev")
endif()

find_package(Boost 1.71 QUIET COMPONENTS unit_test_framework)
if(NOT Boost_FOUND)
  slurry_missing("Boost.Test" "libboost-test-dev")
endif()

find_package(OpenMP QUIET COMPONENTS CXX)
if(NOT OpenMP_CXX_FOUND)
  slurry_missing("OpenMP for C++" "libgomp1 (comes with g++)")
endif()
