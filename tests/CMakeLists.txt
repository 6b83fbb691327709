find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per top-level folder: tests/<folder>/*.cpp.
foreach(folder common solvers dynamics problems fitting experiments)
  file(GLOB MAST_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(MAST_TEST_SOURCES)
    add_executable(test_${folder} ${MAST_TEST_SOURCES})
    target_link_libraries(test_${folder} PRIVATE mast_experiments GTest::gtest GTest::gtest_main ${CMAKE_DL_LIBS})
    target_include_directories(test_${folder} PRIVATE ${MAST_ROOT})  # tests/support/...
    target_compile_definitions(test_${folder} PRIVATE
      MAST_SOURCE_DIR="${MAST_ROOT}" MAST_BINARY="$<TARGET_FILE:mast>" MAST_TEST_BUILD_TYPE="$<CONFIG>")
    gtest_discover_tests(test_${folder} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endif()
endforeach()

# The include directions of the floors and of the rooms of experiments/ (the script's
# self-test first plants one violation of each rule and checks that it is caught).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME include_directions_self_test
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_includes.py --self-test)
add_test(NAME include_directions
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_includes.py ${MAST_ROOT})

if(MAST_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

# An installed, relocated mast used from outside: a consumer CMake project, the program and the
# Python module (tests/consumer/run_installed.sh). Needs everything built, so it runs last.
# Not in a sanitizer build: the consumer, built without the sanitizer, could not link its libraries.
if(NOT MAST_SANITIZE)
add_test(NAME installed_mast COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_installed.sh
  ${PROJECT_BINARY_DIR} ${PROJECT_BINARY_DIR}/installed-test)
set_tests_properties(installed_mast PROPERTIES TIMEOUT 900)
endif()

# The Python module's tests (pytest, tests/python/), against the program of the same build.
if(MAST_BUILD_PYTHON)
  add_test(NAME python_module COMMAND ${MAST_PYTHON_EXECUTABLE} -m pytest ${CMAKE_CURRENT_SOURCE_DIR}/python
    -q -p no:cacheprovider)
  set_tests_properties(python_module PROPERTIES TIMEOUT 900
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;MAST_BINARY=$<TARGET_FILE:mast>;MPLBACKEND=Agg")
endif()
