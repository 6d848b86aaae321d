find_package(GTest REQUIRED)
include(GoogleTest)

# One executable for the model and solvers, one for the CLI (it runs the built binary).
add_executable(gantryplan_tests
  TestHelpers.cpp
  test_instance.cpp
  test_validator.cpp
  test_random.cpp
  test_generator.cpp
  test_nearest_neighbour.cpp
  test_benchmark_readers.cpp
  test_json_formats.cpp
  test_solver_properties.cpp
  test_exact_solver.cpp
  test_local_search.cpp
)
target_include_directories(gantryplan_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gantryplan_tests PRIVATE gantryplan_highlevel gantryplan_environments GTest::gtest GTest::gtest_main)
target_compile_definitions(gantryplan_tests PRIVATE GANTRYPLAN_SHARED_DIR="${GANTRYPLAN_SHARED_DIR}")
gtest_discover_tests(gantryplan_tests DISCOVERY_TIMEOUT 60)

add_executable(gantryplan_cli_tests test_cli.cpp)
target_link_libraries(gantryplan_cli_tests PRIVATE gantryplan_model GTest::gtest GTest::gtest_main)
target_compile_definitions(gantryplan_cli_tests PRIVATE GANTRYPLAN_BINARY="$<TARGET_FILE:gantryplan>"
                           GANTRYPLAN_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(gantryplan_cli_tests gantryplan)
gtest_discover_tests(gantryplan_cli_tests DISCOVERY_TIMEOUT 60)

# The policy tests include torch (slow to compile): their own executable.
find_package(Torch REQUIRED)
add_executable(gantryplan_policy_tests TestHelpers.cpp test_policy.cpp test_distributed_training.cpp)
target_include_directories(gantryplan_policy_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/highlevel/src/policy)
target_link_libraries(gantryplan_policy_tests PRIVATE gantryplan_policy ${TORCH_LIBRARIES} GTest::gtest GTest::gtest_main)
target_compile_options(gantryplan_policy_tests PRIVATE -Wno-unused-parameter)
target_compile_definitions(gantryplan_policy_tests PRIVATE GANTRYPLAN_SHARED_DIR="${GANTRYPLAN_SHARED_DIR}")
gtest_discover_tests(gantryplan_policy_tests DISCOVERY_TIMEOUT 120)

# Low level (FCL, OMPL, OctoMap) and cost matrices.
add_executable(gantryplan_lowlevel_tests TestHelpers.cpp test_lowlevel.cpp test_trajectory.cpp)
target_include_directories(gantryplan_lowlevel_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gantryplan_lowlevel_tests PRIVATE gantryplan_costmap GTest::gtest GTest::gtest_main)
target_compile_definitions(gantryplan_lowlevel_tests PRIVATE GANTRYPLAN_SHARED_DIR="${GANTRYPLAN_SHARED_DIR}"
                           GANTRYPLAN_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(gantryplan_lowlevel_tests DISCOVERY_TIMEOUT 60)
