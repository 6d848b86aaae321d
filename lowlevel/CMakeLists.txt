# lowlevel: tool collision checking (FCL on OctoMap) and OMPL RRT* travel planning.
# Knows nothing of SDVRP solvers; reads workcells from environments.
find_package(ompl REQUIRED)
find_package(fcl REQUIRED)
find_package(octomap REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
add_library(gantryplan_lowlevel
  src/ToolCollisionChecker.cpp
  src/GrownFootprint.cpp
  src/TravelPlane.cpp
  src/TravelPlanner.cpp
  src/CornerRoadmap.cpp
  src/NaiveTravelPlanner.cpp
  src/AxisLimits.cpp
  src/Trajectory.cpp
  src/TrajectoryStitcher.cpp
  src/PassStitcher.cpp
  src/TrajectoryValidator.cpp
  src/TrajectoryExport.cpp
  src/BlendedMove.cpp
  src/MoveShaper.cpp
)
target_include_directories(gantryplan_lowlevel PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(gantryplan_lowlevel SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS} ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(gantryplan_lowlevel PUBLIC gantryplan_environments PRIVATE ${OMPL_LIBRARIES} fcl Eigen3::Eigen ${OCTOMAP_LIBRARIES})
