find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB_RECURSE unit_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/integration/*.cpp)
add_executable(motobalance_tests ${unit_sources})
target_link_libraries(motobalance_tests PRIVATE motobalance::motobalance GTest::gtest_main nlohmann_json::nlohmann_json motobalance_options)
target_compile_definitions(motobalance_tests PRIVATE
  MOTOBALANCE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MOTOBALANCE_CLI="$<TARGET_FILE:motobalance_cli>")
add_dependencies(motobalance_tests motobalance_cli)
gtest_discover_tests(motobalance_tests DISCOVERY_TIMEOUT 60)
