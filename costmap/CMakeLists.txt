# costmap: cost-matrix builders (Euclidean, RRT*, exact oracle) and their caches. Depends on
# lowlevel for planning and on the highlevel instance type it fills; knows nothing of solvers.
add_library(gantryplan_costmap INTERFACE)
target_link_libraries(gantryplan_costmap INTERFACE gantryplan_lowlevel gantryplan_model)
