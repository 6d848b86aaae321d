# environments: workcells and instance generators (the paper's §4.1 floor frame).
add_library(gantryplan_environments
  src/FloorFrameGenerator.cpp
)
target_include_directories(gantryplan_environments PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(gantryplan_environments PUBLIC gantryplan_model)
