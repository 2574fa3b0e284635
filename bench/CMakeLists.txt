find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(motobalance_bench ${bench_sources})
target_link_libraries(motobalance_bench PRIVATE motobalance::motobalance benchmark::benchmark_main motobalance_options)

# The identification's validation on simulated logs (docs/identification.md): a plain program, not a
# benchmark (it prints tables, and runs for minutes), on the seeded runs the tests share
# (tests/support/identify_runs.hpp).
add_executable(motobalance_identify_validation validation/identify_validation.cpp)
target_link_libraries(motobalance_identify_validation PRIVATE motobalance::motobalance motobalance_options)
target_include_directories(motobalance_identify_validation PRIVATE ${PROJECT_SOURCE_DIR}/tests)
