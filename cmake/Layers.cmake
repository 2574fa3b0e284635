# motobalance_layer(name [deps...]): a static library from src/<name>/*.cpp with the public
# headers in include/motobalance/<name>/. Dependencies are the lower layers it may include.
function(motobalance_layer name)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${name}/*.cpp)
  if(NOT sources)  # a layer still being written: keep the target so dependents link
    set(sources ${CMAKE_CURRENT_BINARY_DIR}/empty_${name}.cpp)
    file(WRITE ${sources} "// empty layer ${name}\n")
  endif()
  add_library(motobalance_${name} STATIC ${sources})
  add_library(motobalance::${name} ALIAS motobalance_${name})
  set_target_properties(motobalance_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON
                                                     EXPORT_NAME ${name})
  target_include_directories(motobalance_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(motobalance_${name} PRIVATE $<BUILD_INTERFACE:motobalance_options>)
  foreach(dep IN LISTS ARGN)
    target_link_libraries(motobalance_${name} PUBLIC motobalance_${dep})
  endforeach()
  set_property(GLOBAL APPEND PROPERTY MOTOBALANCE_LAYERS ${name})
  set_property(GLOBAL PROPERTY MOTOBALANCE_LAYER_DEPS_${name} ${ARGN})
endfunction()

# motobalance_embed_text(target symbol file): compiles the text of `file` into `target` as
# `std::string_view motobalance::data::<symbol>()`.
function(motobalance_embed_text target symbol file)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/embedded_data/${symbol}.cpp)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -DINPUT=${file} -DOUTPUT=${out} -DSYMBOL=${symbol}
            -P ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
    DEPENDS ${file} ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
    COMMENT "Embedding ${file}")
  target_sources(${target} PRIVATE ${out})
endfunction()
