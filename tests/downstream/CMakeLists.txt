# A consumer of the installed C++ package: find_package(natmotion) and nothing else.
cmake_minimum_required(VERSION 3.16)
project(natmotion_downstream LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
find_package(natmotion 0.1 CONFIG REQUIRED)
add_executable(natmotion_downstream main.cpp)
target_link_libraries(natmotion_downstream PRIVATE natmotion::natmotion)

# The library's examples, built here against the installed package only.
include(GNUInstallDirs)
add_subdirectory(${CMAKE_CURRENT_LIST_DIR}/../../cpp/examples examples)
