# Models written once, templated on the scalar; integrators; graphs. Depends on Eigen; the
# visibility cones (files named *_cgal.cpp) also on CGAL, compiled apart so that CGAL's headers
# and its -frounding-math stay inside those few translation units. CGAL is private: no public
# header includes it, so consumers of mast::dynamics need no CGAL.
file(GLOB_RECURSE MAST_DYNAMICS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
file(GLOB_RECURSE MAST_DYNAMICS_CGAL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_cgal.cpp)
list(REMOVE_ITEM MAST_DYNAMICS_SOURCES ${MAST_DYNAMICS_CGAL_SOURCES})

add_library(mast_dynamics_cgal OBJECT ${MAST_DYNAMICS_CGAL_SOURCES})
target_include_directories(mast_dynamics_cgal PRIVATE ${MAST_BUILD_INCLUDE})
target_link_libraries(mast_dynamics_cgal PRIVATE CGAL::CGAL Eigen3::Eigen)

mast_add_library(mast_dynamics dynamics ${MAST_DYNAMICS_SOURCES} $<TARGET_OBJECTS:mast_dynamics_cgal>)
target_link_libraries(mast_dynamics PUBLIC mast_common Eigen3::Eigen PRIVATE CGAL::CGAL)
