# lowlevel: tool collision checking (FCL on OctoMap), OMPL RRT* planning, trajectory stitching.
# Knows nothing of SDVRP solvers. The planning code arrives with the low-level issue; the target
# exists now so the dependency direction and the third-party packages are fixed from the start.
find_package(ompl REQUIRED)
find_package(fcl REQUIRED)
find_package(octomap REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
add_library(gantryplan_lowlevel INTERFACE)
target_include_directories(gantryplan_lowlevel INTERFACE ${OMPL_INCLUDE_DIRS} ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(gantryplan_lowlevel INTERFACE ${OMPL_LIBRARIES} fcl ${OCTOMAP_LIBRARIES} Eigen3::Eigen)
