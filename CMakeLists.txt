# motobalance: LTI control library, motorcycle model, thesis reproduction and firmware support.
cmake_minimum_required(VERSION 3.25)
project(motobalance VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

string(COMPARE EQUAL "${CMAKE_SOURCE_DIR}" "${CMAKE_CURRENT_SOURCE_DIR}" MOTOBALANCE_TOP_LEVEL)
option(MOTOBALANCE_BUILD_TESTS "Build the tests" ${MOTOBALANCE_TOP_LEVEL})
option(MOTOBALANCE_BUILD_BENCH "Build the benchmarks" ${MOTOBALANCE_TOP_LEVEL})
option(MOTOBALANCE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

include(GNUInstallDirs)
include(cmake/Dependencies.cmake)
include(cmake/Layers.cmake)

# Options as interface targets: warnings and sanitizers apply to our own code only.
add_library(motobalance_options INTERFACE)
target_compile_options(motobalance_options INTERFACE -Wall -Wextra -Wpedantic -Werror)
if(MOTOBALANCE_SANITIZE)
  target_compile_options(motobalance_options INTERFACE -fsanitize=address,undefined
                                                       -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(motobalance_options INTERFACE -fsanitize=address,undefined)
endif()

# The embedded layer: header-only, C++11, no dependencies.
add_library(motobalance_embedded INTERFACE)
target_include_directories(motobalance_embedded INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/embedded/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
add_library(motobalance::embedded ALIAS motobalance_embedded)

# One static library per layer; the dependency lists are the allowed include directions
# (docs/architecture.md): each layer compiles against an include root holding only the layers it
# may see (cmake/Layers.cmake), and the `Layering` test checks that every direct include is declared.
motobalance_layer(core)
target_link_libraries(motobalance_core PUBLIC Eigen3::Eigen fmt::fmt PRIVATE motobalance_lapack ${CMAKE_DL_LIBS})
motobalance_layer(io core)
motobalance_layer(lti core)
target_link_libraries(motobalance_lti PRIVATE motobalance_lapack)
motobalance_layer(analysis lti core)
target_link_libraries(motobalance_analysis PRIVATE motobalance_lapack)
motobalance_layer(design analysis lti core)
target_link_libraries(motobalance_design PRIVATE motobalance_lapack)
motobalance_layer(plant lti core)
target_link_libraries(motobalance_plant PUBLIC tomlplusplus::tomlplusplus PRIVATE OpenSSL::Crypto)
motobalance_layer(sim design analysis lti core)
motobalance_layer(robot sim plant design analysis lti core embedded)
# The batched robot loop must vectorize across robots: its fall test and min/max are if-converted
# only when floating-point operations may be assumed not to trap (values are unchanged: IEEE results
# are the same, only the exception flags are not kept); no contraction into fused multiply-adds, so
# its AVX2 and AVX-512 kernels round exactly as the baseline one does (RobotBatch.EveryKernelGivesTheSameBits).
set_source_files_properties(src/robot/robot_batch.cpp PROPERTIES COMPILE_OPTIONS "-fno-trapping-math;-ffp-contract=off")
# The identification of a robot from its experiments' logs (above the robot simulator whose plant it
# fits, below the study and the report that use identified robots).
motobalance_layer(identify robot sim plant design analysis lti core embedded)
motobalance_layer(study identify robot sim plant design analysis lti core)
target_link_libraries(motobalance_study PRIVATE tomlplusplus::tomlplusplus)
motobalance_layer(report study identify robot sim plant design analysis lti io core)
target_link_libraries(motobalance_report PUBLIC nlohmann_json::nlohmann_json)

# Built-in data (default study) compiled into the study layer.
motobalance_embed_text(motobalance_study thesis_study_toml ${CMAKE_CURRENT_SOURCE_DIR}/studies/thesis.toml)

add_library(motobalance INTERFACE)
target_link_libraries(motobalance INTERFACE motobalance_core motobalance_io motobalance_lti motobalance_analysis
                                            motobalance_design motobalance_plant motobalance_sim motobalance_robot motobalance_identify
                                            motobalance_study motobalance_report motobalance_embedded)
target_include_directories(motobalance INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                                 $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
add_library(motobalance::motobalance ALIAS motobalance)

add_subdirectory(apps/motobalance)

if(MOTOBALANCE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MOTOBALANCE_BUILD_BENCH)
  add_subdirectory(bench)
endif()

include(cmake/Install.cmake)
