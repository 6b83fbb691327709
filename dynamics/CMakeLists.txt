# Models written once, templated on the scalar; integrators. Depends on Eigen only.
file(GLOB_RECURSE MAST_DYNAMICS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(MAST_DYNAMICS_SOURCES)
  add_library(mast_dynamics STATIC ${MAST_DYNAMICS_SOURCES})
  target_include_directories(mast_dynamics PUBLIC ${MAST_ROOT})
  target_link_libraries(mast_dynamics PUBLIC Eigen3::Eigen)
else()  # header-only while every model is a template
  add_library(mast_dynamics INTERFACE)
  target_include_directories(mast_dynamics INTERFACE ${MAST_ROOT})
  target_link_libraries(mast_dynamics INTERFACE Eigen3::Eigen)
endif()
