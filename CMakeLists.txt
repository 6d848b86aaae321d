cmake_minimum_required(VERSION 3.22)
project(gantryplan VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
add_compile_options(-Wall -Wextra -Wpedantic)

option(GANTRYPLAN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GANTRYPLAN_BUILD_BENCH "Build the Google Benchmark timings" ON)

find_package(PkgConfig REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# Where tests and benchmarks find the read-only shared data (benchmarks, paper).
set(GANTRYPLAN_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "Path to the project's shared/ data folder")

add_subdirectory(highlevel)
add_subdirectory(lowlevel)
add_subdirectory(costmap)
add_subdirectory(environments)
add_subdirectory(apps)
if(GANTRYPLAN_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(GANTRYPLAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
