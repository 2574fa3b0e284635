# Script mode: shows that the include wall of cmake/Layers.cmake holds. For a low layer (core) and a
# middle one (design) it takes the flags the build really compiles that layer with (from
# compile_commands.json, so an include root leaking in through target_link_libraries is seen) and
# compiles small probes with them:
#   (a) a header the layer may use: must compile (positive control);
#   (b) a header of a layer it may not see: must fail, on that header, "No such file or directory";
#   (c) the same include from a private header beside the probe: must fail the same way.
# Inputs: COMPILER, SOURCE_DIR, BINARY_DIR, WORK_DIR.

cmake_minimum_required(VERSION 3.25)

file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
file(READ ${BINARY_DIR}/compile_commands.json commands)
string(JSON n_commands LENGTH "${commands}")
math(EXPR last "${n_commands} - 1")

set(failures "")

# The include, definition and standard flags of the first source of `layer`, in `out`.
function(layer_flags layer out)
  foreach(i RANGE ${last})
    string(JSON file GET "${commands}" ${i} file)
    if(file MATCHES "^${SOURCE_DIR}/src/${layer}/")
      string(JSON command GET "${commands}" ${i} command)
      separate_arguments(args UNIX_COMMAND "${command}")
      set(flags "")
      set(take_next FALSE)
      foreach(a IN LISTS args)
        if(take_next)
          list(APPEND flags "${a}")
          set(take_next FALSE)
        elseif(a MATCHES "^-(I|D|std=)")
          list(APPEND flags "${a}")
        elseif(a STREQUAL "-isystem" OR a STREQUAL "-I")
          list(APPEND flags "${a}")
          set(take_next TRUE)
        endif()
      endforeach()
      set(${out} "${flags}" PARENT_SCOPE)
      return()
    endif()
  endforeach()
  message(FATAL_ERROR "no compile command for a source of src/${layer}/ in compile_commands.json")
endfunction()

# Compiles `source` with `flags`; `rc` and `err` receive the exit status and the diagnostics.
function(probe source flags rc err)
  execute_process(COMMAND ${COMPILER} ${flags} -fsyntax-only ${source}
                  RESULT_VARIABLE result ERROR_VARIABLE diagnostics OUTPUT_QUIET)
  set(${rc} ${result} PARENT_SCOPE)
  set(${err} "${diagnostics}" PARENT_SCOPE)
endfunction()

# Probes layer `layer` with an allowed header and forbidden ones (all must exist in the tree).
function(check_layer layer allowed)
  set(forbidden_headers ${ARGN})
  foreach(h IN ITEMS ${allowed} ${forbidden_headers})
    if(NOT EXISTS ${SOURCE_DIR}/include/${h})
      message(FATAL_ERROR "probe header ${h} is not in include/: update tests/layering/wall.cmake")
    endif()
  endforeach()
  layer_flags(${layer} flags)
  set(root ${BINARY_DIR}/layer-include/${layer})
  if(NOT "-I${root}" IN_LIST flags)
    string(APPEND failures "  ${layer}: not compiled with its own include root ${root}\n")
  endif()
  if("-I${SOURCE_DIR}/include" IN_LIST flags)
    string(APPEND failures "  ${layer}: the whole include/ root leaks into its compilation\n")
  endif()
  set(dir ${WORK_DIR}/${layer})
  file(MAKE_DIRECTORY ${dir})

  file(WRITE ${dir}/allowed.cpp "#include \"${allowed}\"\nint main() { return 0; }\n")
  probe(${dir}/allowed.cpp "${flags}" rc err)
  if(NOT rc EQUAL 0)
    string(APPEND failures "  ${layer} (a): ${allowed} does not compile with the layer's flags:\n${err}\n")
  endif()

  foreach(forbidden IN LISTS forbidden_headers)
    # Either compiler's words for a missing include of `forbidden`.
    string(REGEX REPLACE "([.+])" "\\\\\\1" quoted "${forbidden}")
    set(missing "(${quoted}: No such file or directory|'${quoted}' file not found)")
    string(MAKE_C_IDENTIFIER "${forbidden}" name)

    file(WRITE ${dir}/${name}.cpp "#include \"${forbidden}\"\nint main() { return 0; }\n")
    probe(${dir}/${name}.cpp "${flags}" rc err)
    if(rc EQUAL 0)
      string(APPEND failures "  ${layer} (b): including ${forbidden} compiles: the wall is open\n")
    elseif(NOT err MATCHES "${missing}")
      string(APPEND failures "  ${layer} (b): ${forbidden} failed for another reason:\n${err}\n")
    endif()

    file(WRITE ${dir}/private_${name}.hpp "#pragma once\n#include \"${forbidden}\"\n")
    file(WRITE ${dir}/via_private_${name}.cpp "#include \"private_${name}.hpp\"\nint main() { return 0; }\n")
    probe(${dir}/via_private_${name}.cpp "${flags}" rc err)
    if(rc EQUAL 0)
      string(APPEND failures "  ${layer} (c): ${forbidden} through a private header compiles\n")
    elseif(NOT err MATCHES "private_${name}\\.hpp" OR NOT err MATCHES "${missing}")
      string(APPEND failures "  ${layer} (c): the private header failed for another reason:\n${err}\n")
    endif()
  endforeach()
  set(failures "${failures}" PARENT_SCOPE)
endfunction()

# core sees only itself; design sees analysis, lti and core, not study above it nor plant beside it;
check_layer(core motobalance/core/error.hpp motobalance/lti/state_space.hpp)
check_layer(design motobalance/design/lqr.hpp motobalance/study/designs.hpp motobalance/plant/robot.hpp)
# identify sees the robot layer below it, not the study or the report above it.
check_layer(identify motobalance/robot/robot_plant.hpp motobalance/study/designs.hpp motobalance/report/json.hpp)

if(failures)
  message(FATAL_ERROR "The layer wall does not hold:\n${failures}")
endif()
message(STATUS "Layer wall OK: allowed headers compile, other layers' headers are not found")
