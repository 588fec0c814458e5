cmake_minimum_required(VERSION 3.25)
project(mapmaker VERSION 0.1.0 LANGUAGES CXX)

# CMB map-making with two-level preconditioners (Szydlarski, Grigori & Stompor 2014).
# One library per top folder; sim and solver never depend on each other, the
# experiments library joins them.

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(MAPMAKER_NATIVE "Compile for the build machine's instruction set (-march=native)" OFF)
option(MAPMAKER_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MAPMAKER_BUILD_TESTS "Build the GoogleTest suite" ON)
# The Python module (python/, docs/python.md), where pybind11 and numpy are
# found. Off under the sanitizers: the python3 that would load it is not instrumented.
if(MAPMAKER_SANITIZE)
  option(MAPMAKER_PYTHON "Build the Python module mapmaker (pybind11, numpy)" OFF)
else()
  option(MAPMAKER_PYTHON "Build the Python module mapmaker (pybind11, numpy)" ON)
endif()

include(cmake/Warnings.cmake)
include(cmake/Dependencies.cmake)

# Where the shipped data (the C_ell table) lives; experiments name files relative
# to the repository, so the binaries need to know its root.
set(MAPMAKER_SOURCE_ROOT ${CMAKE_SOURCE_DIR})

add_subdirectory(solver)
add_subdirectory(sim)
add_subdirectory(plots)
add_subdirectory(experiments)
add_subdirectory(bench)
add_subdirectory(report)

if(MAPMAKER_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(MAPMAKER_PYTHON)
  add_subdirectory(python)
endif()
