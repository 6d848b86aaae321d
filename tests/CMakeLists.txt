find_package(GTest REQUIRED)
include(GoogleTest)
# Labels (ctest -L ...): fast (unit tests, seconds), slow (planning and policy, tens of seconds),
# cli (runs the built binary), browser (headless Chromium), install (the installed package).

add_library(gantryplan_test_helpers STATIC TestHelpers.cpp)
target_include_directories(gantryplan_test_helpers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gantryplan_test_helpers PUBLIC gantryplan_model GTest::gtest)
target_compile_definitions(gantryplan_test_helpers PUBLIC GANTRYPLAN_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
                           GANTRYPLAN_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The model, the solvers and core: fast.
add_executable(gantryplan_tests
  test_core.cpp
  test_instance.cpp
  test_validator.cpp
  test_random.cpp
  test_generator.cpp
  test_paper_frame_pins.cpp
  test_frames.cpp
  test_nearest_neighbour.cpp
  test_benchmark_readers.cpp
  test_json_formats.cpp
  test_solver_properties.cpp
  test_exact_solver.cpp
  test_local_search.cpp
  test_start_state.cpp
  test_regions.cpp
  test_decode_plan.cpp
  test_elements.cpp
  test_lines.cpp
)
target_link_libraries(gantryplan_tests PRIVATE gantryplan_test_helpers gantryplan_highlevel gantryplan_environments gantryplan_formats
                      GTest::gtest_main)
gtest_discover_tests(gantryplan_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS fast)

# The command line as a user runs it: one process per call (each loads libtorch), so only what
# needs the binary itself — parsing, exit codes, messages — lives here.
add_executable(gantryplan_cli_tests test_cli.cpp)
target_link_libraries(gantryplan_cli_tests PRIVATE gantryplan_model GTest::gtest GTest::gtest_main)
target_compile_definitions(gantryplan_cli_tests PRIVATE GANTRYPLAN_BINARY="$<TARGET_FILE:gantryplan>"
                           GANTRYPLAN_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(gantryplan_cli_tests gantryplan)
gtest_discover_tests(gantryplan_cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cli)

# The policy tests include torch (slow to compile): their own executable.
find_package(Torch REQUIRED)
add_executable(gantryplan_policy_tests test_policy.cpp test_distributed_training.cpp)
target_include_directories(gantryplan_policy_tests PRIVATE ${CMAKE_SOURCE_DIR}/highlevel/src/policy)
target_link_libraries(gantryplan_policy_tests PRIVATE gantryplan_test_helpers gantryplan_policy ${TORCH_LIBRARIES} GTest::gtest_main)
target_compile_options(gantryplan_policy_tests PRIVATE -Wno-unused-parameter)
gtest_discover_tests(gantryplan_policy_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS slow)

# Low level (FCL, OMPL, OctoMap), cost matrices and the pipeline library.
add_executable(gantryplan_lowlevel_tests test_lowlevel.cpp test_trajectory.cpp test_pipeline.cpp test_hostile_input.cpp test_replan.cpp
  test_fuzz_readers.cpp test_hostile_corpus.cpp test_motion.cpp test_machine.cpp test_element_plan.cpp)
# test_hostile_corpus.cpp runs command lines through the CLI's parser in-process (gantryplan_cli).
target_link_libraries(gantryplan_lowlevel_tests PRIVATE gantryplan_test_helpers gantryplan_pipeline gantryplan_cli GTest::gtest_main)
find_package(octomap REQUIRED)
target_include_directories(gantryplan_lowlevel_tests SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(gantryplan_lowlevel_tests PRIVATE ${OCTOMAP_LIBRARIES})
gtest_discover_tests(gantryplan_lowlevel_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS slow)

# Geometry "exact" (real boxes and cylinders) against hand-computed geometry and FCL's primitives;
# mesh obstacles against the same solids as boxes.
find_package(fcl REQUIRED)
add_executable(gantryplan_exact_geometry_tests test_exact_geometry.cpp test_meshes.cpp)
target_link_libraries(gantryplan_exact_geometry_tests PRIVATE gantryplan_test_helpers gantryplan_costmap fcl GTest::gtest_main)
target_include_directories(gantryplan_exact_geometry_tests SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(gantryplan_exact_geometry_tests PRIVATE ${OCTOMAP_LIBRARIES})
gtest_discover_tests(gantryplan_exact_geometry_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS fast)

# The C++ lines the last commit changed are formatted (.clang-format; scripts/check-format.sh).
add_test(NAME Format.TheLastCommitsChangedLinesAreFormatted COMMAND ${CMAKE_SOURCE_DIR}/scripts/check-format.sh)
set_tests_properties(Format.TheLastCommitsChangedLinesAreFormatted PROPERTIES LABELS fast TIMEOUT 120)
# Every block of docs/benchmarks.md that scripts/benchmarks.sh regenerates has its markers, and no other.
add_test(NAME Docs.EveryBenchmarkBlockHasItsCommandAndMarkers COMMAND ${CMAKE_SOURCE_DIR}/scripts/benchmarks.sh --check)
set_tests_properties(Docs.EveryBenchmarkBlockHasItsCommandAndMarkers PROPERTIES LABELS fast TIMEOUT 60)
# Every `docs/PAGE.md "Section"` a source or doc names is a heading of that page.
add_test(NAME Docs.SectionReferencesNameSectionsThePagesHave COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/check-doc-references.py ${CMAKE_SOURCE_DIR})
set_tests_properties(Docs.SectionReferencesNameSectionsThePagesHave PROPERTIES LABELS fast TIMEOUT 60)

# The installed package, as another project uses it.
add_test(NAME Install.ConsumerBuildsAgainstTheInstalledPackage
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/consumer_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(Install.ConsumerBuildsAgainstTheInstalledPackage PROPERTIES LABELS install TIMEOUT 600)

# The Python bindings (python/tests), with Debian's pytest.
if(GANTRYPLAN_BUILD_PYTHON)
  add_test(NAME Python.Bindings
           COMMAND ${GANTRYPLAN_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_SOURCE_DIR}/python/tests)
  set_tests_properties(Python.Bindings PROPERTIES LABELS slow ENVIRONMENT "PYTHONPATH=${GANTRYPLAN_PYTHON_BUILD_ROOT}"
                       TIMEOUT 600)
  # The package as a user installs it: pip install ./python into a fresh virtual environment.
  add_test(NAME Python.PackageInstallsIntoAVirtualEnvironment
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/python_package_test.sh ${GANTRYPLAN_PYTHON_EXECUTABLE} ${CMAKE_BINARY_DIR}
                   ${CMAKE_SOURCE_DIR})
  set_tests_properties(Python.PackageInstallsIntoAVirtualEnvironment PROPERTIES LABELS install TIMEOUT 300)
endif()

# The pipeline's pictures in-process: the plan viewer's scene and page, training-log pictures.
add_executable(gantryplan_apps_tests PlanFixture.cpp test_plan_viewer.cpp test_training_curve.cpp)
target_link_libraries(gantryplan_apps_tests PRIVATE gantryplan_test_helpers gantryplan_pipeline GTest::gtest_main)
target_include_directories(gantryplan_apps_tests PRIVATE ${CMAKE_SOURCE_DIR}/pipeline/src)  # the embedded viewer files
gtest_discover_tests(gantryplan_apps_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS fast)

# plan.html in headless Chromium (label "browser"; `ctest -L browser`). Chromium is a dependency
# (scripts/setup.sh): when configure cannot find it the tests fail and say so.
find_package(ZLIB REQUIRED)
find_program(GANTRYPLAN_CHROMIUM NAMES chromium chromium-browser google-chrome DOC "Chromium for the plan viewer's browser tests")
add_executable(gantryplan_browser_tests PlanFixture.cpp test_plan_viewer_browser.cpp)
target_link_libraries(gantryplan_browser_tests PRIVATE gantryplan_test_helpers gantryplan_pipeline ZLIB::ZLIB GTest::gtest_main)
target_compile_definitions(gantryplan_browser_tests PRIVATE GANTRYPLAN_CHROMIUM="${GANTRYPLAN_CHROMIUM}")
gtest_discover_tests(gantryplan_browser_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS browser TIMEOUT 120)
