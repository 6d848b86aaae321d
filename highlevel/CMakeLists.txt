# highlevel sees only an instance with a cost matrix: no OMPL, FCL or OctoMap here.
# gantryplan_model: the SDVRP model (instance, solution, validator, cost) and file formats;
#   everything else in the project may depend on it.
# gantryplan_highlevel: the solvers; only apps and tests depend on it.
add_library(gantryplan_model
  src/AtomicFile.cpp
  src/BenchmarkReaders.cpp
  src/CostEvaluator.cpp
  src/Instance.cpp
  src/InstanceJson.cpp
  src/JsonView.cpp
  src/Random.cpp
  src/Solution.cpp
  src/SolutionJson.cpp
  src/Solver.cpp
  src/Validator.cpp
)
target_include_directories(gantryplan_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(gantryplan_model PUBLIC nlohmann_json::nlohmann_json Threads::Threads)

pkg_check_modules(CBC REQUIRED IMPORTED_TARGET cbc)
add_library(gantryplan_highlevel
  src/DeliveryFlow.cpp
  src/ExactSolver.cpp
  src/GeneticSolver.cpp
  src/LocalSearchSolver.cpp
  src/NearestNeighbourSolver.cpp
  src/ShortestPaths.cpp
  src/SubsetTsp.cpp
  src/SolverRegistry.cpp
)
target_link_libraries(gantryplan_highlevel PUBLIC gantryplan_model PRIVATE PkgConfig::CBC)
