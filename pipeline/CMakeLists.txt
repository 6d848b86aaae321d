# pipeline: gantryplan as a library: the main job (plan), its exports, compare, the bench batch
# runner, the training distributions and the shipped data's location. What commands, Python and
# other programs call; the only library that wires solvers, environments and cost maps together.
# The plan viewer's page, script and vendored three.js go into the library as data (docs/viewer.md).
set(viewer_dir ${CMAKE_SOURCE_DIR}/viewer)
set(viewer_assets plan-page.html plan-viewer.js vendor/three/LICENSE vendor/three/three.core.js vendor/three/three.module.js
  vendor/three/addons/controls/OrbitControls.js)
list(TRANSFORM viewer_assets PREPEND ${viewer_dir}/ OUTPUT_VARIABLE viewer_asset_files)
list(JOIN viewer_assets "|" viewer_asset_list)
set(viewer_assets_cpp ${CMAKE_CURRENT_BINARY_DIR}/ViewerAssets.generated.cpp)
add_custom_command(OUTPUT ${viewer_assets_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${viewer_assets_cpp} -DBASE_DIR=${viewer_dir} -DFILES=${viewer_asset_list}
          -DHEADER=ViewerAssets.h -DNAMESPACE=gantryplan -DTABLE=kViewerAssets -P ${CMAKE_SOURCE_DIR}/cmake/EmbedFiles.cmake
  DEPENDS ${viewer_asset_files} ${CMAKE_SOURCE_DIR}/cmake/EmbedFiles.cmake
  COMMENT "Embedding the plan viewer (viewer/) into the pipeline library"
  VERBATIM)

add_library(gantryplan_pipeline
  ${viewer_assets_cpp}
  src/AutoSolver.cpp
  src/BenchBatch.cpp
  src/Compare.cpp
  src/DataPaths.cpp
  src/ElementInspection.cpp
  src/ElementPlan.cpp
  src/ElementPlanFiles.cpp
  src/ElementSimulation.cpp
  src/ExecutionState.cpp
  src/Machine.cpp
  src/MapPlacement.cpp
  src/PaperReference.cpp
  src/Plan.cpp
  src/PlanFiles.cpp
  src/PlanPicture.cpp
  src/PlanViewer.cpp
  src/Replan.cpp
  src/Simulator.cpp
  src/SizeSweep.cpp
  src/Solvers.cpp
  src/TrainingCurve.cpp
  src/TrainingDistributions.cpp
  src/ViewerAssets.cpp
)
target_include_directories(gantryplan_pipeline PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Not linked: the policy library, which the policy solvers load when they first decode (built with it).
add_dependencies(gantryplan_pipeline gantryplan_policy)
target_link_libraries(gantryplan_pipeline PUBLIC gantryplan_highlevel gantryplan_environments gantryplan_formats
                      gantryplan_costmap gantryplan_lowlevel PRIVATE ${CMAKE_DL_LIBS} ${OCTOMAP_LIBRARIES})
find_package(octomap REQUIRED)
target_include_directories(gantryplan_pipeline PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(gantryplan_pipeline SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_compile_definitions(gantryplan_pipeline PRIVATE GANTRYPLAN_VERSION="${PROJECT_VERSION}"
                           GANTRYPLAN_DATA_FROM_LIBRARY="${GANTRYPLAN_DATA_FROM_LIBRARY}")
