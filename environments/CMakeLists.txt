# environments: frames (floor, wall, multi) and their generators, workcells (tasks, tool, obstacles,
# OctoMap) and shipped scenarios.
find_package(octomap REQUIRED)
find_package(assimp REQUIRED)  # mesh obstacles (STL, OBJ, ...)
add_library(gantryplan_environments
  src/Element.cpp
  src/ElementWork.cpp
  src/Frame.cpp
  src/FloorFrameGenerator.cpp
  src/FrameElement.cpp
  src/FrameGenerator.cpp
  src/MultiFrameLayout.cpp
  src/TaskCountTarget.cpp
  src/TriangleMesh.cpp
  src/WallFrameGenerator.cpp
  src/WorkspaceLayout.cpp
  src/Workcell.cpp
  src/WorkcellGenerator.cpp
  src/WorkcellMap.cpp
)
target_include_directories(gantryplan_environments PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(gantryplan_environments SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(gantryplan_environments PUBLIC gantryplan_model PRIVATE ${OCTOMAP_LIBRARIES} assimp::assimp)
