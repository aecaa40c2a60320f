cmake_minimum_required(VERSION 3.16)
project(natmotion VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BUILD_SHARED_LIBS "Build natmotion as a shared library" ON)
option(NATMOTION_BUILD_TESTS "Build the C++ tests" ON)
option(NATMOTION_BUILD_BENCHMARKS "Build the C++ benchmarks" ON)
option(NATMOTION_BUILD_EXAMPLES "Build the C++ examples" ON)
option(NATMOTION_BUILD_PYTHON "Build the Python extension module" OFF)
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
