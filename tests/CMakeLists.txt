find_package(GTest REQUIRED)
include(GoogleTest)
# One test binary per layer: tests/unit/<layer>/ is compiled with that layer's own include root
# (cmake/Layers.cmake), so a layer's tests see only the headers the layer itself may use, and an
# include of a higher layer fails to compile there as it would in the layer. tests/unit/embedded/
# sees the embedded layer only, tests/unit/firmware/ the embedded layer and the firmware's
# board-independent sources; the integration tests (the CLI, the goldens) see the whole include/.
get_property(layers GLOBAL PROPERTY MOTOBALANCE_LAYERS)
string(REPLACE ";" ":" lapack_folders "${MOTOBALANCE_LAPACK_FOLDERS}")
set(firmware_dir ${PROJECT_SOURCE_DIR}/firmware/MotoBalance)
set(test_binaries)
foreach(suite IN LISTS layers ITEMS embedded firmware integration)
  if(suite STREQUAL "integration")
    file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/integration/*.cpp)
  else()
    file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${suite}/*.cpp)
  endif()
  if(NOT sources)
    continue()
  endif()
  set(target motobalance_tests_${suite})
  add_executable(${target} ${sources})
  target_link_libraries(${target} PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json motobalance_options)
  if(suite STREQUAL "integration")
    target_link_libraries(${target} PRIVATE motobalance::motobalance)
  elseif(suite STREQUAL "embedded" OR suite STREQUAL "firmware")
    target_link_libraries(${target} PRIVATE motobalance_embedded)
  else()
    target_link_libraries(${target} PRIVATE motobalance_${suite})
    target_include_directories(${target} PRIVATE ${PROJECT_BINARY_DIR}/layer-include/${suite})
  endif()
  if(suite STREQUAL "firmware")
    target_include_directories(${target} PRIVATE ${firmware_dir}/src)
  endif()
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE
    MOTOBALANCE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MOTOBALANCE_CLI="$<TARGET_FILE:motobalance_cli>"
    # The expected BLAS/LAPACK of a run (core/lapack_library): the configured one, or the one a
    # test's environment chose.
    MOTOBALANCE_LAPACK_FOLDERS="${lapack_folders}")
  add_dependencies(${target} motobalance_cli)
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60)
  list(APPEND test_binaries ${target})
endforeach()
# `motobalance_tests` builds them all.
add_custom_target(motobalance_tests DEPENDS ${test_binaries})

# The same tests under the other BLAS/LAPACK implementation(s), chosen for the run by
# LD_LIBRARY_PATH (which overrides the programs' RUNPATH, and reaches the CLI the integration tests
# start): a result that only one implementation's rounding gives fails here, not on a user's
# machine. Tests named lapack-<kind>/<suite>.<test>; LapackInUse checks the choice took effect.
if(MOTOBALANCE_LAPACK STREQUAL "reference")
  set(other_lapacks openblas)
elseif(MOTOBALANCE_LAPACK STREQUAL "openblas")
  set(other_lapacks reference)
else()
  set(other_lapacks reference openblas)
endif()
foreach(kind IN LISTS other_lapacks)
  motobalance_lapack_folders(${kind} folders)
  string(REPLACE ";" ":" folders "${folders}")
  foreach(target IN LISTS test_binaries)
    # The identification's statistical runs on wheel and release logs call no BLAS/LAPACK (the fit
    # is Eigen's, the logs' simulation RK4; a debugger's breakpoints on every LAPACKE_ function
    # stay silent), so they are not repeated; a balance log's controller design does, and runs.
    set(filter "*")
    if(target STREQUAL "motobalance_tests_identify")
      set(filter "-IdentifyAccuracy.*")
    endif()
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 TEST_PREFIX "lapack-${kind}/"
                         TEST_LIST ${target}_${kind} TEST_FILTER "${filter}"
                         PROPERTIES ENVIRONMENT "LD_LIBRARY_PATH=${folders}"
                                    LABELS lapack-${kind})
  endforeach()
endforeach()

# The layer table of CMakeLists.txt, enforced on the includes.
set(layer_spec "embedded=")
foreach(l IN LISTS layers)
  get_property(deps GLOBAL PROPERTY MOTOBALANCE_LAYER_DEPS_${l})
  string(REPLACE ";" "," deps "${deps}")
  list(APPEND layer_spec "${l}=${deps}")
endforeach()
add_test(NAME Layering COMMAND ${CMAKE_COMMAND} "-DLAYERS=${layer_spec}" -DROOT=${PROJECT_SOURCE_DIR}
                               -P ${PROJECT_SOURCE_DIR}/cmake/CheckLayering.cmake)
# The compiler's wall: each layer's own include root hides the layers it may not use.
add_test(NAME LayeringWall
         COMMAND ${CMAKE_COMMAND} -DCOMPILER=${CMAKE_CXX_COMPILER} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DBINARY_DIR=${PROJECT_BINARY_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/layering_wall
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/layering/wall.cmake)
# The regex check reads private headers too.
add_test(NAME LayeringCheckPrivateHeaders
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/layering_check
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_regex.cmake)

# The embedded layer as the firmware compiles it: C++11, -fno-exceptions -fno-rtti, warnings as
# errors, every class instantiated in float and double, and no heap or exception symbol needed.
find_program(MOTOBALANCE_NM nm)
add_test(NAME EmbeddedCxx11
         COMMAND ${CMAKE_COMMAND} -DCOMPILER=${CMAKE_CXX_COMPILER}
                 -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/embedded/cxx11_all.cpp
                 -DINCLUDE=${PROJECT_SOURCE_DIR}/embedded/include -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/embedded_cxx11
                 -DNM=${MOTOBALANCE_NM} -P ${CMAKE_CURRENT_SOURCE_DIR}/embedded/check_cxx11.cmake)

# The Cortex-M0+ cross build, the QEMU replay and the instruction counts (tests/target).
add_subdirectory(target)

# Formatting: clang-format must leave every C++ file unchanged.
find_program(CLANG_FORMAT clang-format)
if(CLANG_FORMAT)
  file(GLOB_RECURSE format_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/*.hpp ${PROJECT_SOURCE_DIR}/src/*.cpp
       ${PROJECT_SOURCE_DIR}/apps/*.cpp ${PROJECT_SOURCE_DIR}/apps/*.hpp ${PROJECT_SOURCE_DIR}/tests/*.cpp
       ${PROJECT_SOURCE_DIR}/tests/*.hpp ${PROJECT_SOURCE_DIR}/embedded/*.hpp ${PROJECT_SOURCE_DIR}/bench/*.cpp
       ${PROJECT_SOURCE_DIR}/tests/*.h ${PROJECT_SOURCE_DIR}/firmware/*.h ${PROJECT_SOURCE_DIR}/firmware/*.cpp
       ${PROJECT_SOURCE_DIR}/firmware/*.ino)
  # The generated gains headers are formatted by their generator (golden-tested bytes).
  list(FILTER format_files EXCLUDE REGEX "/gains\\.h$")
  add_test(NAME ClangFormat COMMAND ${CLANG_FORMAT} --dry-run --Werror ${format_files})
endif()

# Packaging: install into a temporary prefix and build a consumer with find_package(motobalance).
# A sanitized build installs sanitized static libraries: the consumer links the runtimes too.
set(consumer_flags "")
if(MOTOBALANCE_SANITIZE)
  set(consumer_flags "-fsanitize=address,undefined")
endif()
add_test(NAME InstallAndFindPackage
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_test -DCONSUMER_FLAGS=${consumer_flags}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/package/run.cmake)
set_tests_properties(InstallAndFindPackage PROPERTIES TIMEOUT 300)

# The firmware (firmware/MotoBalance): the Balance sketch, the library's sources and the shim of the
# Arduino, Wire and Motor Carrier APIs, compiled as the board compiles C++ (gnu++11, no exceptions or
# RTTI), and the software-in-the-loop test that binds them to the robot simulator.
add_library(motobalance_firmware_sketch STATIC firmware/balance_sketch.cpp firmware/shim/shim.cpp
                                               ${firmware_dir}/src/Bno055.cpp)
set_target_properties(motobalance_firmware_sketch PROPERTIES CXX_STANDARD 11 CXX_EXTENSIONS ON)
target_include_directories(motobalance_firmware_sketch PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/firmware/shim
                           PRIVATE ${firmware_dir}/src ${firmware_dir}/examples/Balance)
target_compile_options(motobalance_firmware_sketch PRIVATE -fno-exceptions -fno-rtti -Wall -Wextra -Wpedantic
                                                           -Werror -Wdouble-promotion)
add_executable(motobalance_firmware_sil firmware/sil_test.cpp)
target_link_libraries(motobalance_firmware_sil PRIVATE motobalance::motobalance motobalance_firmware_sketch
                                                       GTest::gtest_main motobalance_options)
target_include_directories(motobalance_firmware_sil PRIVATE ${firmware_dir}/src ${firmware_dir}/examples/Balance)
gtest_discover_tests(motobalance_firmware_sil DISCOVERY_TIMEOUT 60)

# Every JSON document the program writes against its schema (docs/contract.md, docs/schemas/).
# Debian's interpreter, not the first python3 on PATH: python3-jsonschema is installed for it.
set(MOTOBALANCE_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with the jsonschema module (python3-jsonschema)")
add_test(NAME JsonSchemas
         COMMAND ${CMAKE_COMMAND} -DPYTHON=${MOTOBALANCE_PYTHON}
                 -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/schemas/check_json_outputs.py
                 -DCLI=$<TARGET_FILE:motobalance_cli> -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/json_schemas -P ${CMAKE_CURRENT_SOURCE_DIR}/schemas/run.cmake)

# The committed gains header of the Balance example is what `motobalance export` writes today.
add_test(NAME FirmwareGainsUpToDate
         COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:motobalance_cli>
                 -DCOMMITTED=${firmware_dir}/examples/Balance/gains.h
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/firmware_gains.h
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware/check_gains.cmake)
# The two longest tests (the kit verdict of `export`, every JSON document) start first: on a
# fresh build ctest has no timings yet and would otherwise start them last, the suite then waiting
# on one of them alone.
set_tests_properties(FirmwareGainsUpToDate PROPERTIES COST 100000)
set_tests_properties(JsonSchemas PROPERTIES COST 50000)
