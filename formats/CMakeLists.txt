# formats: readers and writers of other systems' files (WUP elements from CAD/CAM), each its own
# small file, into the environments' models (docs/elements.md).
add_library(gantryplan_formats
  src/WupReader.cpp
  src/WupWriter.cpp
)
target_include_directories(gantryplan_formats PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(gantryplan_formats PUBLIC gantryplan_environments)
