# NLPs and simulations built from dynamics models and solvers.
file(GLOB_RECURSE MAST_PROBLEMS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
mast_add_library(mast_problems problems ${MAST_PROBLEMS_SOURCES})
target_link_libraries(mast_problems PUBLIC mast_dynamics mast_solvers)
