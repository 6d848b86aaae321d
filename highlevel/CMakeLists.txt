# highlevel sees only an instance with a cost matrix: no OMPL, FCL or OctoMap here.
# gantryplan_model: the SDVRP model (instance, solution, validator, cost) and file formats;
#   everything else in the project may depend on it.
# gantryplan_highlevel: the solvers; only apps and tests depend on it.
add_library(gantryplan_model
  src/BenchmarkReaders.cpp
  src/CostEvaluator.cpp
  src/Instance.cpp
  src/LineInstance.cpp
  src/InstanceJson.cpp
  src/Solution.cpp
  src/GiantTour.cpp
  src/Regions.cpp
  src/SolutionJson.cpp
  src/Solver.cpp
  src/Validator.cpp
)
target_include_directories(gantryplan_model PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(gantryplan_model PUBLIC gantryplan_core)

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
  src/PassSequence.cpp
  src/lines/LineExactSolver.cpp
  src/lines/LineGeneticSolver.cpp
  src/lines/LineLocalSearch.cpp
  src/lines/LineNearestNeighbour.cpp
  src/lines/LineSolvers.cpp
  src/DecodePlan.cpp
  src/PolicyConfig.cpp
  src/PolicyPlugin.cpp
  src/PolicySolver.cpp
  src/ValidationShares.cpp
)
target_link_libraries(gantryplan_highlevel PUBLIC gantryplan_model PRIVATE PkgConfig::CBC ${CMAKE_DL_LIBS})
# The policy solvers load the policy library beside this one on their first decode (PolicyPlugin.h).
target_compile_definitions(gantryplan_highlevel PRIVATE GANTRYPLAN_POLICY_LIBRARY_NAME="$<TARGET_FILE_NAME:gantryplan_policy>")

# gantryplan_policy: the attention policy (libtorch). Its own shared library, loaded with dlopen by
# gantryplan_highlevel's PolicySolver on the first decode (src/PolicyPlugin.h), so that nothing
# else links torch or pays for its headers and a program that never decodes never loads it.
find_package(Torch REQUIRED)
add_library(gantryplan_policy SHARED
  src/policy/AttentionModel.cpp
  src/policy/ModelFile.cpp
  src/policy/PolicyBatch.cpp
  src/policy/TrainingLog.cpp
  src/policy/TorchPolicySolver.cpp
  src/policy/RankGroup.cpp
  src/policy/Rollout.cpp
  src/policy/RolloutRandomStreams.cpp
  src/policy/SdvrpState.cpp
  src/policy/TeacherActions.cpp
  src/policy/SynchronizedBatchNorm.cpp
  src/policy/Trainer.cpp
)
target_include_directories(gantryplan_policy PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/policy ${CMAKE_CURRENT_SOURCE_DIR}/src)
# Distributed training uses torch's c10d Gloo process group (RankGroup.cpp). Its header needs
# Gloo's headers (libgloo-dev) and is guarded by the macro torch was built with.
find_path(GLOO_INCLUDE_DIR gloo/algorithm.h REQUIRED)
target_include_directories(gantryplan_policy PRIVATE ${GLOO_INCLUDE_DIR})
target_compile_definitions(gantryplan_policy PRIVATE USE_C10D_GLOO)
target_link_libraries(gantryplan_policy PUBLIC gantryplan_highlevel PRIVATE ${TORCH_LIBRARIES} ${CMAKE_DL_LIBS})
target_compile_options(gantryplan_policy PRIVATE -Wno-unused-parameter)
