# motobalance_layer(name [deps...]): a static library from src/<name>/*.cpp with the public
# headers in include/motobalance/<name>/. Dependencies are the lower layers it may include
# (`embedded`, the header-only folder, is linked publicly: robot's headers (embedded_params,
# monte_carlo, robot_batch) hold its types, so the layers above robot see it too).
#
# The wall: a layer is compiled with its own include root, layer-include/<name>/ in the build tree,
# whose motobalance/ folder holds one symbolic link per visible layer (itself and the transitive
# closure of its deps, since a dep's headers include that dep's deps). An include of any other
# layer's header, from a public header, a source or a private header, is "No such file or
# directory". Layer targets carry no include root in their interface, so linking a layer does not
# widen the view; the umbrella target `motobalance` gives the whole include/ to apps and tests.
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
  target_link_libraries(motobalance_${name} PRIVATE $<BUILD_INTERFACE:motobalance_options>)
  set(visible ${name})
  foreach(dep IN LISTS ARGN)
    if(dep STREQUAL "embedded")
      target_link_libraries(motobalance_${name} PUBLIC motobalance_embedded)
      continue()
    endif()
    get_property(dep_visible GLOBAL PROPERTY MOTOBALANCE_LAYER_VISIBLE_${dep})
    if(NOT dep_visible)
      message(FATAL_ERROR "layer ${name}: dependency ${dep} is not a layer declared before it")
    endif()
    list(APPEND visible ${dep_visible})
    target_link_libraries(motobalance_${name} PUBLIC motobalance_${dep})
  endforeach()
  list(REMOVE_DUPLICATES visible)
  set(root ${PROJECT_BINARY_DIR}/layer-include/${name})
  file(REMOVE_RECURSE ${root})  # a dependency removed since the last configure must disappear
  file(MAKE_DIRECTORY ${root}/motobalance)
  foreach(v IN LISTS visible)
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/include/motobalance/${v} ${root}/motobalance/${v} SYMBOLIC)
  endforeach()
  target_include_directories(motobalance_${name} PRIVATE ${root})
  set_property(GLOBAL APPEND PROPERTY MOTOBALANCE_LAYERS ${name})
  set_property(GLOBAL PROPERTY MOTOBALANCE_LAYER_DEPS_${name} ${ARGN})
  set_property(GLOBAL PROPERTY MOTOBALANCE_LAYER_VISIBLE_${name} ${visible})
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
