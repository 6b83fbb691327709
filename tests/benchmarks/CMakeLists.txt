find_package(benchmark REQUIRED)
file(GLOB MAST_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(MAST_BENCH_SOURCES)
  add_executable(mast_bench ${MAST_BENCH_SOURCES})
  target_link_libraries(mast_bench PRIVATE mast_experiments benchmark::benchmark benchmark::benchmark_main)
  target_include_directories(mast_bench PRIVATE ${MAST_ROOT})  # tests/support/...
  target_compile_definitions(mast_bench PRIVATE MAST_SOURCE_DIR="${MAST_ROOT}")
endif()
