cmake_minimum_required(VERSION 3.25)
# C is enabled too: PCL's and VTK's find modules need it (see ../shared/MACHINE.md).
project(copilot_testbed VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(COPILOT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(COPILOT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(COPILOT_BUILD_BENCH "Build the micro-benchmarks" ON)

include(cmake/copilot.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(urdfdom REQUIRED)
find_package(console_bridge REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# Layers, lowest first; each library links only the ones above it in this list.
add_subdirectory(stack)
add_subdirectory(worlds)
add_subdirectory(sim)
add_subdirectory(bench)

if(COPILOT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
