# Data schemas and readers, calibration, metrics.
file(GLOB_RECURSE MAST_FITTING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
mast_add_library(mast_fitting fitting ${MAST_FITTING_SOURCES})
target_link_libraries(mast_fitting PUBLIC mast_problems)
