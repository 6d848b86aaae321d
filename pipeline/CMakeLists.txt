# pipeline: gantryplan as a library: the main job (plan), its exports, compare, the bench batch
# runner, the training distributions and the shipped data's location. What commands, Python and
# other programs call; the only library that wires solvers, environments and cost maps together.
add_library(gantryplan_pipeline
  src/BenchBatch.cpp
  src/Compare.cpp
  src/DataPaths.cpp
  src/MapPlacement.cpp
  src/PaperReference.cpp
  src/Plan.cpp
  src/PlanFiles.cpp
  src/PlanPicture.cpp
  src/Solvers.cpp
  src/TrainingDistributions.cpp
)
target_include_directories(gantryplan_pipeline PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/gantryplan>)
target_link_libraries(gantryplan_pipeline PUBLIC gantryplan_highlevel gantryplan_policy gantryplan_environments
                      gantryplan_costmap gantryplan_lowlevel PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(gantryplan_pipeline PRIVATE GANTRYPLAN_VERSION="${PROJECT_VERSION}"
                           GANTRYPLAN_DATA_FROM_LIBRARY="${GANTRYPLAN_DATA_FROM_LIBRARY}")
