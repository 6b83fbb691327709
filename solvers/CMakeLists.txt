# The NLP core, its back-ends (Ipopt and NLopt stay private to this target) and closed forms.
file(GLOB_RECURSE MAST_SOLVERS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(mast_solvers STATIC ${MAST_SOLVERS_SOURCES})
target_include_directories(mast_solvers PUBLIC ${MAST_ROOT})
target_link_libraries(mast_solvers PUBLIC Eigen3::Eigen PRIVATE PkgConfig::IPOPT NLopt::nlopt)
