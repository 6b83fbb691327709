# The Python module `mast` (pybind11): a package folder with __init__.py and the compiled
# extension mast._core, linked to the shared mast libraries. In the build tree it is
# build/python/mast (PYTHONPATH=build/python); installed, <prefix>/lib/python3.X/dist-packages/mast,
# which Debian's python searches by itself for the prefix /usr/local.
# Debian's python3 (with python3-numpy) unless told otherwise: the python3 on PATH may be another.
if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

file(GLOB MAST_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# NO_EXTRAS: no link-time optimisation and no strip (the link stays quick on two cores).
pybind11_add_module(mast_python MODULE NO_EXTRAS ${MAST_PYTHON_SOURCES})
target_include_directories(mast_python PRIVATE ${MAST_BUILD_INCLUDE})
target_link_libraries(mast_python PRIVATE mast_experiments)

set(MAST_PYTHON_PACKAGE ${PROJECT_BINARY_DIR}/python/mast)
set(MAST_PYTHON_INSTALL_DIR lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages
  CACHE STRING "Where the Python package mast is installed, relative to the prefix")
file(RELATIVE_PATH MAST_PYTHON_TO_LIB /${MAST_PYTHON_INSTALL_DIR}/mast /${CMAKE_INSTALL_LIBDIR})
set_target_properties(mast_python PROPERTIES OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${MAST_PYTHON_PACKAGE}
  INSTALL_RPATH "$ORIGIN/${MAST_PYTHON_TO_LIB}")
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/mast/__init__.py ${MAST_PYTHON_PACKAGE}/__init__.py COPYONLY)
set(MAST_PYTHON_EXECUTABLE ${Python_EXECUTABLE} CACHE INTERNAL "The python the module is built for")

install(TARGETS mast_python LIBRARY DESTINATION ${MAST_PYTHON_INSTALL_DIR}/mast)
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/mast/__init__.py DESTINATION ${MAST_PYTHON_INSTALL_DIR}/mast)
