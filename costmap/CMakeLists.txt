# costmap: cost-matrix builders (Euclidean, RRT*, exact oracle) and their caches. Depends on
# lowlevel for planning and on the model's instance type it fills; knows nothing of solvers.
add_library(gantryplan_costmap
  src/CostMatrixCache.cpp
  src/EuclideanCostBuilder.cpp
  src/IncrementalCosts.cpp
  src/MoveTable.cpp
  src/OracleCostBuilder.cpp
  src/LayeredMoveOracle.cpp
  src/TangentGraph.cpp
  src/TravelCheck.cpp
  src/PathCostMatrix.cpp
  src/RandomTasks.cpp
  src/RrtStarCostBuilder.cpp
)
target_include_directories(gantryplan_costmap PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
find_package(octomap REQUIRED)
target_include_directories(gantryplan_costmap SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(gantryplan_costmap PUBLIC gantryplan_lowlevel gantryplan_model PRIVATE ${OCTOMAP_LIBRARIES})
