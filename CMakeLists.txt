cmake_minimum_required(VERSION 3.16)
project(natmotion VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BUILD_SHARED_LIBS "Build natmotion as a shared library" ON)
# A wheel build (scikit-build-core defines SKBUILD) builds the extension module alone by default. A tree
# configured with more keeps it: `make` builds the C++ tests and the wheel in one tree, compiling the core once.
if(DEFINED SKBUILD)
  set(NATMOTION_CPP_EXTRAS_DEFAULT OFF)
  set(NATMOTION_PYTHON_DEFAULT ON)
else()
  set(NATMOTION_CPP_EXTRAS_DEFAULT ON)
  set(NATMOTION_PYTHON_DEFAULT OFF)
endif()
option(NATMOTION_BUILD_TESTS "Build the C++ tests" ${NATMOTION_CPP_EXTRAS_DEFAULT})
option(NATMOTION_BUILD_BENCHMARKS "Build the C++ benchmarks" ${NATMOTION_CPP_EXTRAS_DEFAULT})
option(NATMOTION_BUILD_EXAMPLES "Build the C++ examples" ${NATMOTION_CPP_EXTRAS_DEFAULT})
option(NATMOTION_BUILD_PYTHON "Build the Python extension module" ${NATMOTION_PYTHON_DEFAULT})
# scikit-build-core passes SKBUILD on each of its configures; kept in the cache, it would make a later plain
# configure of the same tree take the wheel's defaults for options it has not seen yet.
unset(SKBUILD CACHE)
# -march=native needs Eigen's alignment pinned to what Debian's KDL was built with, or KDL crashes.
option(NATMOTION_NATIVE "Compile with -march=native (pins EIGEN_MAX_ALIGN_BYTES=16 for Debian's KDL)" OFF)

include(GNUInstallDirs)
include(cmake/dependencies.cmake)

add_subdirectory(cpp)

if(NATMOTION_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests/cpp)
endif()
if(NATMOTION_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
