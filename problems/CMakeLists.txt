# NLPs and simulations built from dynamics models and solvers.
file(GLOB_RECURSE MAST_PROBLEMS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
mast_add_library(mast_problems problems ${MAST_PROBLEMS_SOURCES})
target_link_libraries(mast_problems PUBLIC mast_dynamics mast_solvers)

# The certificate checker decides positive definiteness in exact rational arithmetic (GMP's C++
# interface) and encloses roundings with Boost.Interval (header-only). Both stay private: no
# public header includes them, so consumers of the shared library need neither.
pkg_check_modules(GMP REQUIRED IMPORTED_TARGET gmpxx gmp)
find_path(BOOST_INTERVAL_INCLUDE_DIR boost/numeric/interval.hpp)
if(NOT BOOST_INTERVAL_INCLUDE_DIR)
  message(FATAL_ERROR "Boost.Interval not found (need boost/numeric/interval.hpp). "
    "Install the Debian package libboost-dev (scripts/install-deps.sh does).")
endif()
target_include_directories(mast_problems SYSTEM PRIVATE ${BOOST_INTERVAL_INCLUDE_DIR})
target_link_libraries(mast_problems PRIVATE PkgConfig::GMP)
