# Installation and the exported CMake package: find_package(motobalance) gives motobalance::motobalance.
include(CMakePackageConfigHelpers)
get_property(layers GLOBAL PROPERTY MOTOBALANCE_LAYERS)
set(layer_targets "")
foreach(l IN LISTS layers)
  list(APPEND layer_targets motobalance_${l})
endforeach()
set_target_properties(motobalance PROPERTIES EXPORT_NAME motobalance)
set_target_properties(motobalance_embedded PROPERTIES EXPORT_NAME embedded)
install(TARGETS ${layer_targets} motobalance motobalance_embedded motobalance_lapack motobalance_options
        EXPORT motobalanceTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS motobalance_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
if(EXISTS ${PROJECT_SOURCE_DIR}/embedded/include)
  install(DIRECTORY embedded/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
install(EXPORT motobalanceTargets NAMESPACE motobalance:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/motobalance)
configure_package_config_file(cmake/motobalanceConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/motobalanceConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/motobalance)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/motobalanceConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/motobalanceConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/motobalanceConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/motobalance)
