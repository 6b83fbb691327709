cmake_minimum_required(VERSION 3.21)
project(mast VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The libraries are shared and position-independent: a consumer then needs only their public
# dependencies (Eigen, and nlohmann_json for the experiments harness), never Ipopt, NLopt, CSDP,
# CGAL or MPI, and the Python module links the same libraries.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Inside mast, calls between its own functions need not go through the PLT.
add_compile_options($<$<CXX_COMPILER_ID:GNU>:-fno-semantic-interposition>)
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Built as a subproject (add_subdirectory), mast builds its libraries only unless asked.
option(MAST_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(MAST_BUILD_PROGRAM "Build the mast command line (needs CLI11 and Open MPI)" ${PROJECT_IS_TOP_LEVEL})
option(MAST_BUILD_TESTS "Build the tests (needs the program)" ${PROJECT_IS_TOP_LEVEL})
option(MAST_BUILD_BENCHMARKS "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(MAST_BUILD_PYTHON "Build the Python module (pybind11)" ${PROJECT_IS_TOP_LEVEL})
if(MAST_BUILD_TESTS AND NOT MAST_BUILD_PROGRAM)
  message(FATAL_ERROR "MAST_BUILD_TESTS=ON needs MAST_BUILD_PROGRAM=ON (the CLI tests run the program)")
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

add_compile_options(-Wall -Wextra -Wpedantic)
if(MAST_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
# The build tree mirrors the install tree (libraries in <libdir>, shipped configs in
# <datadir>/mast/experiments), so the program finds its configs the same way in both.
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR})
file(RELATIVE_PATH MAST_LIB_TO_EXPERIMENTS /${CMAKE_INSTALL_LIBDIR} /${CMAKE_INSTALL_DATADIR}/mast/experiments)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(NLopt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# Header-only; CGAL's own config would otherwise override the build type.
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL REQUIRED)
if(MAST_BUILD_PROGRAM)
  find_package(CLI11 REQUIRED)
  # Open MPI for `mpirun -n K mast sweep`; only the program links it, and uses its C interface
  # (the CXX component because mast is compiled as C++).
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()

# Every target includes with the project's prefix, #include "mast/solvers/nlp/problem.hpp", as
# consumers of the installed headers do. In the build tree that prefix is a folder of links to
# the source folders, beside the generated mast/version.hpp.
set(MAST_ROOT ${CMAKE_CURRENT_SOURCE_DIR})
set(MAST_BUILD_INCLUDE ${PROJECT_BINARY_DIR}/include)
set(MAST_LIBRARY_FOLDERS common dynamics solvers problems fitting experiments)
foreach(folder IN LISTS MAST_LIBRARY_FOLDERS)
  file(MAKE_DIRECTORY ${MAST_BUILD_INCLUDE}/mast)
  file(CREATE_LINK ${MAST_ROOT}/${folder} ${MAST_BUILD_INCLUDE}/mast/${folder} SYMBOLIC)
endforeach()
configure_file(cmake/version.hpp.in ${MAST_BUILD_INCLUDE}/mast/version.hpp @ONLY)
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_DATADIR}/mast)
file(CREATE_LINK ${MAST_ROOT}/experiments ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_DATADIR}/mast/experiments SYMBOLIC)

# mast_add_library(NAME folder SOURCES...): a shared library exported as mast::<folder>.
function(mast_add_library target folder)
  add_library(${target} SHARED ${ARGN})
  add_library(mast::${folder} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${folder}
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${MAST_BUILD_INCLUDE}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(${target} PUBLIC cxx_std_20)
endfunction()

add_subdirectory(common)
add_subdirectory(dynamics)
add_subdirectory(solvers)
add_subdirectory(problems)
add_subdirectory(fitting)
add_subdirectory(experiments)

include(cmake/install_rules.cmake)

if(MAST_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
