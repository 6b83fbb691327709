# cmake --install BUILD --prefix P: the libraries, their headers under P/include/mast/, the
# program, the shipped configs, plot scripts and data (P/share/mast/experiments), and the CMake
# package: find_package(mast CONFIG REQUIRED [COMPONENTS solvers dynamics ...]) gives mast::common, mast::solvers,
# mast::dynamics, mast::problems, mast::fitting and mast::experiments.
include(CMakePackageConfigHelpers)
set(MAST_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/mast)

install(TARGETS mast_common mast_dynamics mast_solvers mast_problems mast_fitting mast_experiments
  EXPORT mastTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
if(MAST_BUILD_PROGRAM)
  install(TARGETS mast RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

foreach(folder IN LISTS MAST_LIBRARY_FOLDERS)
  install(DIRECTORY ${MAST_ROOT}/${folder}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mast/${folder}
    FILES_MATCHING PATTERN "*.hpp"
    PATTERN "cli" EXCLUDE PATTERN "python" EXCLUDE)
endforeach()
install(FILES ${MAST_BUILD_INCLUDE}/mast/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mast)

install(DIRECTORY ${MAST_ROOT}/experiments/ DESTINATION ${CMAKE_INSTALL_DATADIR}/mast/experiments
  FILES_MATCHING PATTERN "*.toml" PATTERN "*.py" PATTERN "data/*"
  PATTERN "cli" EXCLUDE PATTERN "python" EXCLUDE)
install(FILES ${MAST_ROOT}/LICENSE ${MAST_ROOT}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

install(EXPORT mastTargets NAMESPACE mast:: DESTINATION ${MAST_CMAKE_DIR})
configure_package_config_file(${MAST_ROOT}/cmake/mastConfig.cmake.in
  ${PROJECT_BINARY_DIR}/mastConfig.cmake INSTALL_DESTINATION ${MAST_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/mastConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/mastConfig.cmake ${PROJECT_BINARY_DIR}/mastConfigVersion.cmake
  DESTINATION ${MAST_CMAKE_DIR})
