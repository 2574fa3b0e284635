# Script mode: shows that cmake/CheckLayering.cmake reads private headers (src/<layer>/**/*.hpp) and
# wants every direct include declared. It runs the check on tiny fake trees in WORK_DIR:
#   a private header including a declared dep passes (positive control);
#   a private header including an upper layer fails, naming the file;
#   a private header including a dep of a dep (visible to the compiler, not declared) fails.
# Inputs: SOURCE_DIR, WORK_DIR.

cmake_minimum_required(VERSION 3.25)

set(layers "core=;analysis=core;design=analysis;study=design,analysis,core")
set(failures "")

# Runs the check on a tree whose src/design/sub/private.hpp includes `header`.
function(run_check name header rc out)
  set(root ${WORK_DIR}/${name})
  file(REMOVE_RECURSE ${root})
  foreach(l IN ITEMS core analysis design study)
    file(WRITE ${root}/include/motobalance/${l}/x.hpp "#pragma once\n")
  endforeach()
  file(WRITE ${root}/src/design/x.cpp "#include \"motobalance/design/x.hpp\"\n")
  file(WRITE ${root}/src/design/sub/private.hpp "#pragma once\n#include \"${header}\"\n")
  execute_process(COMMAND ${CMAKE_COMMAND} "-DLAYERS=${layers}" -DROOT=${root}
                          -P ${SOURCE_DIR}/cmake/CheckLayering.cmake
                  RESULT_VARIABLE result OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr)
  set(${rc} ${result} PARENT_SCOPE)
  set(${out} "${stdout}${stderr}" PARENT_SCOPE)
endfunction()

run_check(declared motobalance/analysis/x.hpp rc out)
if(NOT rc EQUAL 0)
  string(APPEND failures "  a declared include was refused:\n${out}\n")
endif()

run_check(upward motobalance/study/x.hpp rc out)
if(rc EQUAL 0)
  string(APPEND failures "  an upward include in a private header passed\n")
elseif(NOT out MATCHES "src/design/sub/private\\.hpp: layer 'design' may not include 'study'")
  string(APPEND failures "  the upward include failed without naming it:\n${out}\n")
endif()

run_check(undeclared motobalance/core/x.hpp rc out)
if(rc EQUAL 0)
  string(APPEND failures "  an undeclared (transitive only) include in a private header passed\n")
elseif(NOT out MATCHES "src/design/sub/private\\.hpp: layer 'design' may not include 'core'")
  string(APPEND failures "  the undeclared include failed without naming it:\n${out}\n")
endif()

if(failures)
  message(FATAL_ERROR "CheckLayering.cmake does not see private headers:\n${failures}")
endif()
message(STATUS "CheckLayering.cmake checks private headers")
