cmake_minimum_required(VERSION 3.22)
project(graspx VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GRASPX_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GRASPX_BUILD_BENCH "Build the benchmarks" ON)
option(GRASPX_WITH_MPI "Share graspx build among MPI ranks" ON)

# --- Dependencies (Debian packages, installed by scripts/setup.sh) ---------
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)
find_package(assimp REQUIRED)
find_package(ccd)      # no version: the Debian config file rejects one
find_package(fcl REQUIRED)
find_package(urdfdom)  # no version, see above
find_package(Qhull REQUIRED)
find_package(Bullet REQUIRED MODULE)  # CONFIG mode is broken on Debian
if(GRASPX_WITH_MPI)
  find_package(MPI COMPONENTS C)
endif()

set(GRASPX_WARNINGS -Wall -Wextra)
include(cmake/graspx.cmake)

add_subdirectory(core)
add_subdirectory(objects)
add_subdirectory(hands)
add_subdirectory(planner)
add_subdirectory(dynamics)
add_subdirectory(database)
add_subdirectory(cli)
graspx_add_umbrella()

if(GRASPX_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GRASPX_BUILD_BENCH)
  add_subdirectory(bench)
endif()
