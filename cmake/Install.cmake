# `cmake --install` puts the libraries, their headers, the CLI, the shipped models and scenarios
# under a prefix, with a package configuration so that `find_package(gantryplan)` gives the
# targets gantryplan::pipeline (the whole job), gantryplan::highlevel (solvers only), etc.
include(CMakePackageConfigHelpers)

set(GANTRYPLAN_LIBRARIES gantryplan_core gantryplan_model gantryplan_highlevel gantryplan_policy
    gantryplan_environments gantryplan_formats gantryplan_lowlevel gantryplan_costmap gantryplan_pipeline)
foreach(target ${GANTRYPLAN_LIBRARIES})
  string(REPLACE "gantryplan_" "" short ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${short})
endforeach()

install(TARGETS ${GANTRYPLAN_LIBRARIES} EXPORT gantryplanTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS gantryplan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(part core highlevel lowlevel costmap environments formats pipeline)
  install(DIRECTORY ${CMAKE_SOURCE_DIR}/${part}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
install(DIRECTORY ${CMAKE_SOURCE_DIR}/models/ DESTINATION ${GANTRYPLAN_DATA_INSTALL_DIR}/models
        FILES_MATCHING PATTERN "*.pt" PATTERN "*.log.csv" PATTERN "README.md")
install(DIRECTORY ${CMAKE_SOURCE_DIR}/environments/scenarios/ DESTINATION ${GANTRYPLAN_DATA_INSTALL_DIR}/scenarios)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/environments/machines/ DESTINATION ${GANTRYPLAN_DATA_INSTALL_DIR}/machines)

set(GANTRYPLAN_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/gantryplan)
install(EXPORT gantryplanTargets NAMESPACE gantryplan:: DESTINATION ${GANTRYPLAN_CMAKE_DIR})
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/gantryplanConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/gantryplanConfig.cmake INSTALL_DESTINATION ${GANTRYPLAN_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/gantryplanConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/gantryplanConfig.cmake ${CMAKE_BINARY_DIR}/gantryplanConfigVersion.cmake
        DESTINATION ${GANTRYPLAN_CMAKE_DIR})
