# apps: the gantryplan CLI; the only place that wires solvers, environments and costmaps together.

# The plan viewer's page, script and vendored three.js go into the binary as data (docs/viewer.md).
set(viewer_dir ${CMAKE_SOURCE_DIR}/viewer)
set(viewer_assets plan-page.html plan-viewer.js vendor/three/LICENSE vendor/three/three.core.js vendor/three/three.module.js
  vendor/three/addons/controls/OrbitControls.js)
list(TRANSFORM viewer_assets PREPEND ${viewer_dir}/ OUTPUT_VARIABLE viewer_asset_files)
list(JOIN viewer_assets "|" viewer_asset_list)
set(viewer_assets_cpp ${CMAKE_CURRENT_BINARY_DIR}/ViewerAssets.generated.cpp)
add_custom_command(OUTPUT ${viewer_assets_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${viewer_assets_cpp} -DBASE_DIR=${viewer_dir} -DFILES=${viewer_asset_list}
          -DHEADER=ViewerAssets.h -DNAMESPACE=gantryplan::cli -DTABLE=kViewerAssets -P ${CMAKE_SOURCE_DIR}/cmake/EmbedFiles.cmake
  DEPENDS ${viewer_asset_files} ${CMAKE_SOURCE_DIR}/cmake/EmbedFiles.cmake
  COMMENT "Embedding the plan viewer (viewer/) into the binary"
  VERBATIM)

add_library(gantryplan_cli STATIC
  CliSupport.cpp
  PlanPicture.cpp
  PlanViewer.cpp
  TrainingCurve.cpp
  ViewerAssets.cpp
  ${viewer_assets_cpp}
  BenchBatch.cpp
  commands/GenerateCommand.cpp
  commands/SolveCommand.cpp
  commands/PlanCommand.cpp
  commands/BenchCommand.cpp
  commands/BenchCostsCommand.cpp
  commands/BenchClutteredCommand.cpp
  commands/CompareCommand.cpp
  commands/ReportCommand.cpp
  commands/TrainCommand.cpp
  commands/WorkcellCommands.cpp
)
target_include_directories(gantryplan_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gantryplan_cli PUBLIC gantryplan_highlevel gantryplan_policy gantryplan_environments gantryplan_costmap CLI11::CLI11)
target_compile_definitions(gantryplan_cli PRIVATE GANTRYPLAN_MODEL_DIR="${CMAKE_SOURCE_DIR}/models"
  GANTRYPLAN_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/environments/scenarios" GANTRYPLAN_VERSION="${PROJECT_VERSION}")

add_executable(gantryplan main.cpp)
target_compile_definitions(gantryplan PRIVATE GANTRYPLAN_VERSION="${PROJECT_VERSION}")
target_link_libraries(gantryplan PRIVATE gantryplan_cli)
