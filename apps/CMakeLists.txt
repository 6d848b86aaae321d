# apps: the gantryplan CLI. Commands parse options, call the pipeline library and print.
add_library(gantryplan_cli STATIC
  CliSupport.cpp
  commands/GenerateCommand.cpp
  commands/InspectCommand.cpp
  commands/SolveCommand.cpp
  commands/PlanCommand.cpp
  commands/BenchCommand.cpp
  commands/BenchCostsCommand.cpp
  commands/BenchClutteredCommand.cpp
  commands/BenchSizesCommand.cpp
  commands/CompareCommand.cpp
  commands/ReplanCommands.cpp
  commands/ReportCommand.cpp
  commands/SimulateCommand.cpp
  commands/TrainCommand.cpp
  commands/WorkcellCommands.cpp
)
target_include_directories(gantryplan_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gantryplan_cli PUBLIC gantryplan_pipeline CLI11::CLI11)

add_executable(gantryplan main.cpp)
target_link_libraries(gantryplan PRIVATE gantryplan_cli)
