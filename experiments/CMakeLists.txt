# Configs, runners, results (the library mast::experiments), the `mast` command line (cli/, the
# program only) and the Python module (python/).
file(GLOB_RECURSE MAST_EXPERIMENTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# The command line's files go into the program only, so the library needs neither CLI11 nor MPI.
list(FILTER MAST_EXPERIMENTS_SOURCES EXCLUDE REGEX ".*/experiments/(cli|python)/.*")

# The git revision is written at build time (not configure time) so provenance stays current.
set(MAST_REVISION_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/revision.cpp)
add_custom_target(mast_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${MAST_ROOT} -DOUTPUT=${MAST_REVISION_CPP}
          -P ${MAST_ROOT}/cmake/write_revision.cmake
  BYPRODUCTS ${MAST_REVISION_CPP}
  COMMENT "Recording the git revision")

mast_add_library(mast_experiments experiments ${MAST_EXPERIMENTS_SOURCES} ${MAST_REVISION_CPP})
add_dependencies(mast_experiments mast_revision)
target_link_libraries(mast_experiments PUBLIC mast_fitting mast_problems nlohmann_json::nlohmann_json
  PRIVATE tomlplusplus::tomlplusplus ${CMAKE_DL_LIBS})
target_compile_definitions(mast_experiments PRIVATE MAST_LIB_TO_EXPERIMENTS="${MAST_LIB_TO_EXPERIMENTS}")
# The build type recorded in provenance (on the one file that reads it, so others do not rebuild).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/results/provenance.cpp PROPERTIES
  COMPILE_DEFINITIONS "MAST_BUILD_TYPE=\"$<CONFIG>\"")

if(MAST_BUILD_PROGRAM)
  file(GLOB MAST_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
  add_executable(mast ${MAST_CLI_SOURCES})
  target_link_libraries(mast PRIVATE mast_experiments CLI11::CLI11 MPI::MPI_CXX)
  # Built into the build tree's own folder; installed beside <libdir> with an $ORIGIN rpath.
  set_target_properties(mast PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endif()

if(MAST_BUILD_PYTHON)
  add_subdirectory(python)
endif()
