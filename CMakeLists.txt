cmake_minimum_required(VERSION 3.22)
project(gantryplan VERSION 0.3.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
add_compile_options(-Wall -Wextra -Wpedantic)
# __FILE__ in macros (torch's checks and registrations among them) must not carry the source path
# into installed binaries: they are found relative to the install prefix, never the source tree.
add_compile_options(-fmacro-prefix-map=${CMAKE_SOURCE_DIR}/=)

option(GANTRYPLAN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GANTRYPLAN_BUILD_BENCH "Build the Google Benchmark timings" ON)
option(GANTRYPLAN_BUILD_PYTHON "Build the Python bindings (pybind11)" ON)
# Shared libraries: other programs, the Python module and the CLI load one copy, and the shipped
# data is found beside the library wherever it is installed.
option(BUILD_SHARED_LIBS "Build gantryplan's libraries as shared libraries" ON)
# AddressSanitizer + UndefinedBehaviorSanitizer on everything gantryplan compiles (scripts/sanitize.sh
# builds the fast tests and the fuzzer with it in build-asan/; docs/robustness.md). Any report
# aborts the test that caused it (-fno-sanitize-recover).
option(GANTRYPLAN_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(GANTRYPLAN_SANITIZE)
  set(GANTRYPLAN_SANITIZE_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_compile_options(${GANTRYPLAN_SANITIZE_FLAGS})
  add_link_options(${GANTRYPLAN_SANITIZE_FLAGS})
endif()

include(GNUInstallDirs)
# The build tree mirrors the install layout (PREFIX/lib, PREFIX/share/gantryplan), so the one
# relative path from the libraries to the data holds in both.
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR})
set(GANTRYPLAN_DATA_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/gantryplan)
file(RELATIVE_PATH GANTRYPLAN_DATA_FROM_LIBRARY /${CMAKE_INSTALL_LIBDIR} /${GANTRYPLAN_DATA_INSTALL_DIR})
set(GANTRYPLAN_BUILD_DATA_DIR ${CMAKE_BINARY_DIR}/${GANTRYPLAN_DATA_INSTALL_DIR})
file(MAKE_DIRECTORY ${GANTRYPLAN_BUILD_DATA_DIR})
file(CREATE_LINK ${CMAKE_SOURCE_DIR}/models ${GANTRYPLAN_BUILD_DATA_DIR}/models SYMBOLIC)
file(CREATE_LINK ${CMAKE_SOURCE_DIR}/environments/scenarios ${GANTRYPLAN_BUILD_DATA_DIR}/scenarios SYMBOLIC)
file(CREATE_LINK ${CMAKE_SOURCE_DIR}/environments/machines ${GANTRYPLAN_BUILD_DATA_DIR}/machines SYMBOLIC)
# Installed binaries find the installed libraries relative to themselves.
file(RELATIVE_PATH GANTRYPLAN_LIB_FROM_BIN /${CMAKE_INSTALL_BINDIR} /${CMAKE_INSTALL_LIBDIR})
set(CMAKE_INSTALL_RPATH "$ORIGIN;$ORIGIN/${GANTRYPLAN_LIB_FROM_BIN}")

find_package(PkgConfig REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(core)
add_subdirectory(highlevel)
add_subdirectory(lowlevel)
add_subdirectory(costmap)
add_subdirectory(environments)
add_subdirectory(formats)
add_subdirectory(pipeline)
add_subdirectory(apps)
if(GANTRYPLAN_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(GANTRYPLAN_BUILD_BENCH)
  add_subdirectory(bench)
endif()

include(cmake/Install.cmake)

if(GANTRYPLAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
