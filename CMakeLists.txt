# humanoid_nbv: C++ engine (one static library per pipeline stage) + pybind11 extension.
#
# Plain CMake:      cmake --preset dev && cmake --build --preset dev && ctest --preset dev
# Python package:   pip install .   (scikit-build-core drives this file with HNBV_BUILD_PYTHON=ON)
cmake_minimum_required(VERSION 3.20)
project(humanoid_nbv VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON) # static stage libraries are linked into the extension
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HNBV_BUILD_PYTHON "Build the pybind11 extension humanoid_nbv._core" OFF)
option(HNBV_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HNBV_BUILD_BENCHMARKS "Build the C++ benchmark programs" ON)
option(HNBV_WITH_EGL "Build the EGL (surfaceless) GL backend beside OSMesa" ON)
option(HNBV_WITH_OSMESA "Build the OSMesa GL backend where libOSMesa is found (OFF: EGL only, as \
with a Mesa without OSMesa)" ON)
option(HNBV_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(HnbvOptions)
include(Dependencies)
include(HnbvStage)

# Pipeline stages in dependency order: each stage may link only the stages before it.
set(HNBV_STAGES core scene sensor grid render nbv robot posture registration modeling)

add_subdirectory(cpp)

# The OctoMap castRay baselines: compared against by the tests and benchmarks, not offered to
# users (benchmarks/baselines/).
if((HNBV_BUILD_TESTS OR HNBV_BUILD_BENCHMARKS) AND TARGET hnbv::render)
  add_subdirectory(benchmarks/baselines)
endif()

if(HNBV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests/cpp)
endif()

if(HNBV_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/CMakeLists.txt)
  add_subdirectory(benchmarks)
endif()

if(HNBV_BUILD_PYTHON)
  add_subdirectory(python/bindings)
endif()
