file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp)
add_executable(motobalance_cli ${cli_sources})
set_target_properties(motobalance_cli PROPERTIES OUTPUT_NAME motobalance)
target_link_libraries(motobalance_cli PRIVATE motobalance::motobalance CLI11::CLI11 motobalance_options)
