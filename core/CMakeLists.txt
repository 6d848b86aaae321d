# core: what every part of gantryplan shares and nothing else: the point type, the error type,
# seeded random numbers, JSON access with file/field errors, atomic files, CSV, a stopwatch.
add_library(gantryplan_core
  src/AtomicFile.cpp
  src/Csv.cpp
  src/Error.cpp
  src/Fingerprint.cpp
  src/JsonView.cpp
  src/Point3.cpp
  src/Random.cpp
)
target_include_directories(gantryplan_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(gantryplan_core PUBLIC nlohmann_json::nlohmann_json Threads::Threads)
