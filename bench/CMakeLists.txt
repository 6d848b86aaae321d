# Google Benchmark timings of the solvers on the paper's first seed-123 instance.
find_package(benchmark REQUIRED)
add_executable(gantryplan_benchmarks solvers_benchmark.cpp)
target_link_libraries(gantryplan_benchmarks PRIVATE gantryplan_pipeline benchmark::benchmark)

# RRT* matrices against the true geodesic, voxel vs exact geometry (docs/benchmarks.md, "Exact geometry").
add_executable(gantryplan_geometry_accuracy geometry_accuracy.cpp)
target_link_libraries(gantryplan_geometry_accuracy PRIVATE gantryplan_costmap)

# The floor under region decoding: each region of the cut solved by ls (docs/experiments/policy-decoding.md, "What the cut allows").
add_executable(gantryplan_region_cut_floor region_cut_floor.cpp)
target_link_libraries(gantryplan_region_cut_floor PRIVATE gantryplan_pipeline)

# Continued plans of large frames, the policy whole and in regions (docs/experiments/policy-decoding.md, "Continued plans of large frames").
add_executable(gantryplan_continued_regions continued_regions.cpp)
target_link_libraries(gantryplan_continued_regions PRIVATE gantryplan_pipeline)

# Two regions models on the same frames and references (docs/experiments/policy-decoding.md, "A wall-heavy regions model").
add_executable(gantryplan_region_models region_models.cpp)
target_link_libraries(gantryplan_region_models PRIVATE gantryplan_pipeline)

# Regions decoded under each of the 8 symmetries (docs/experiments/policy-decoding.md, "Orientation").
add_executable(gantryplan_orientation orientation.cpp)
target_link_libraries(gantryplan_orientation PRIVATE gantryplan_pipeline)

# Real elements' sequences against the file's order, nearest neighbour and long ls (docs/benchmarks.md, "Nail lines").
add_executable(gantryplan_element_sequencing element_sequencing.cpp)
target_link_libraries(gantryplan_element_sequencing PRIVATE gantryplan_pipeline)

# How ls on nail lines converges by patience and seed (docs/experiments/line-search.md).
add_executable(gantryplan_line_search_sweep line_search_sweep.cpp)
target_link_libraries(gantryplan_line_search_sweep PRIVATE gantryplan_pipeline)
