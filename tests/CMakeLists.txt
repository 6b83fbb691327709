find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per top-level folder: tests/<folder>/*.cpp.
foreach(folder solvers dynamics problems fitting experiments)
  file(GLOB MAST_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(MAST_TEST_SOURCES)
    add_executable(test_${folder} ${MAST_TEST_SOURCES})
    target_link_libraries(test_${folder} PRIVATE mast_experiments GTest::gtest GTest::gtest_main)
    target_compile_definitions(test_${folder} PRIVATE
      MAST_SOURCE_DIR="${MAST_ROOT}" MAST_BINARY="$<TARGET_FILE:mast>")
    gtest_discover_tests(test_${folder} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endif()
endforeach()

if(MAST_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
