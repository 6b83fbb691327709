# The NLP core, its back-ends (Ipopt, NLopt and CSDP stay private to this library: no public
# header includes them, and consumers need none of them) and closed forms.
file(GLOB_RECURSE MAST_SOLVERS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
mast_add_library(mast_solvers solvers ${MAST_SOLVERS_SOURCES})
target_link_libraries(mast_solvers PUBLIC mast_common Eigen3::Eigen PRIVATE PkgConfig::IPOPT NLopt::nlopt)

# CSDP (Debian libsdp-dev) solves the LMIs of solvers/sdp/. It ships neither a CMake package nor a
# pkg-config file, so header and library are found by hand; it calls LAPACK and BLAS. (Its static
# library is not position-independent, so the shared library links libsdp.so.)
find_path(CSDP_INCLUDE_DIR csdp/declarations.h)
find_library(CSDP_LIBRARY NAMES sdp)
find_package(LAPACK)
if(NOT CSDP_INCLUDE_DIR OR NOT CSDP_LIBRARY OR NOT LAPACK_FOUND)
  message(FATAL_ERROR
    "CSDP not found (need csdp/declarations.h, libsdp and LAPACK/BLAS; got include "
    "'${CSDP_INCLUDE_DIR}', library '${CSDP_LIBRARY}', LAPACK '${LAPACK_FOUND}'). "
    "Install the Debian package libsdp-dev (scripts/install-deps.sh does), or set "
    "CSDP_INCLUDE_DIR and CSDP_LIBRARY.")
endif()
target_include_directories(mast_solvers PRIVATE ${CSDP_INCLUDE_DIR})
target_link_libraries(mast_solvers PRIVATE ${CSDP_LIBRARY} LAPACK::LAPACK ${CMAKE_DL_LIBS})
