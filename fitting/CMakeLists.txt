# Data schemas and readers, calibration, metrics.
file(GLOB_RECURSE MAST_FITTING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(mast_fitting STATIC ${MAST_FITTING_SOURCES})
target_include_directories(mast_fitting PUBLIC ${MAST_ROOT})
target_link_libraries(mast_fitting PUBLIC mast_problems)
