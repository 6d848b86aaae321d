# apps: the gantryplan CLI; the only place that wires solvers, environments and costmaps together.
add_library(gantryplan_cli STATIC
  CliSupport.cpp
  PlanPicture.cpp
  BenchBatch.cpp
  commands/GenerateCommand.cpp
  commands/SolveCommand.cpp
  commands/PlanCommand.cpp
  commands/BenchCommand.cpp
  commands/BenchCostsCommand.cpp
  commands/BenchClutteredCommand.cpp
  commands/CompareCommand.cpp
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
