# Python bindings: `import gantryplan` (python/gantryplan/__init__.py over the compiled
# _gantryplan module). Built for Debian's /usr/bin/python3, whose numpy, pytest and pybind11
# are Debian packages; the package lands in build/python/gantryplan.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG REQUIRED)

# NO_EXTRAS: no link-time optimisation (minutes of serial LTO for a thin binding layer) and no strip.
pybind11_add_module(_gantryplan NO_EXTRAS bindings.cpp)
target_link_libraries(_gantryplan PRIVATE gantryplan_pipeline)
set(GANTRYPLAN_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/gantryplan)
set_target_properties(_gantryplan PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${GANTRYPLAN_PYTHON_DIR}
                      INSTALL_RPATH "$ORIGIN/../../..")
configure_file(gantryplan/__init__.py ${GANTRYPLAN_PYTHON_DIR}/__init__.py COPYONLY)
set(GANTRYPLAN_PYTHON_BUILD_ROOT ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "")
set(GANTRYPLAN_PYTHON_EXECUTABLE ${Python_EXECUTABLE} CACHE INTERNAL "")

# Installed as PREFIX/lib/python3/dist-packages/gantryplan (Debian's layout for python3 modules).
set(GANTRYPLAN_PYTHON_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages/gantryplan)
install(TARGETS _gantryplan LIBRARY DESTINATION ${GANTRYPLAN_PYTHON_INSTALL_DIR})
install(FILES gantryplan/__init__.py DESTINATION ${GANTRYPLAN_PYTHON_INSTALL_DIR})
