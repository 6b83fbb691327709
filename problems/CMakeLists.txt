# NLPs and simulations built from dynamics models and solvers.
file(GLOB_RECURSE MAST_PROBLEMS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
mast_add_library(mast_problems problems ${MAST_PROBLEMS_SOURCES})
target_link_libraries(mast_problems PUBLIC mast_dynamics mast_solvers)

# The certificate checker decides positive definiteness in exact integer arithmetic (GMP's C++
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
# Matrix exponentials of the checker are enclosed in MPFI's multiple-precision intervals (MPFR
# underneath); private as well.
find_path(MPFI_INCLUDE_DIR mpfi.h)
find_library(MPFI_LIBRARY mpfi)
find_library(MPFR_LIBRARY mpfr)
if(NOT MPFI_INCLUDE_DIR OR NOT MPFI_LIBRARY OR NOT MPFR_LIBRARY)
  message(FATAL_ERROR "MPFI/MPFR not found (need mpfi.h, libmpfi, libmpfr). "
    "Install the Debian package libmpfi-dev (scripts/install-deps.sh does).")
endif()
target_include_directories(mast_problems SYSTEM PRIVATE ${MPFI_INCLUDE_DIR})
target_link_libraries(mast_problems PRIVATE ${MPFI_LIBRARY} ${MPFR_LIBRARY})
