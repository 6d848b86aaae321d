# A program of someone else's that plans a workcell with gantryplan: built against the installed
# package (cmake -DCMAKE_PREFIX_PATH=<gantryplan prefix>), never against the source tree.
cmake_minimum_required(VERSION 3.22)
project(gantryplan_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(gantryplan 0.3 REQUIRED)
add_executable(plan_workcell main.cpp)
target_link_libraries(plan_workcell PRIVATE gantryplan::pipeline)
