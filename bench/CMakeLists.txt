find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(motobalance_bench ${bench_sources})
target_link_libraries(motobalance_bench PRIVATE motobalance::motobalance benchmark::benchmark_main motobalance_options)
