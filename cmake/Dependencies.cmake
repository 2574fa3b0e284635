# Third-party dependencies, all Debian packages (scripts/deps.sh installs them).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
# libcrypto (libssl-dev): SHA-256 of the logs an identified robot file records.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
find_package(LAPACK REQUIRED)

# LAPACK(E) as one internal interface target: only the numerics layers link it.
add_library(motobalance_lapack INTERFACE)
target_link_libraries(motobalance_lapack INTERFACE PkgConfig::LAPACKE ${LAPACK_LIBRARIES})

# Which BLAS/LAPACK the programs load. The link is against Debian's generic libblas.so.3 and
# liblapack.so.3, which the system's alternatives point at one implementation or another (the
# reference, OpenBLAS, BLIS...): a result could then depend on what else is installed. The
# programs built here carry a RUNPATH to the chosen implementation's folder instead, so they load
# it whatever the alternatives say; LD_LIBRARY_PATH still overrides it for a run (the test suite
# runs its numerics under the other implementation that way, tests/CMakeLists.txt).
#   reference: Debian's reference BLAS and LAPACK (libblas3, liblapack3): one code path on every
#              x86-64 processor, so the same bits on every machine; the default.
#   openblas:  OpenBLAS (libopenblas0-pthread): kernels chosen for the processor at load time.
#   system:    whatever the alternatives provide (no RUNPATH).
set(MOTOBALANCE_LAPACK "reference" CACHE STRING "BLAS/LAPACK the programs load: reference, openblas or system")
set_property(CACHE MOTOBALANCE_LAPACK PROPERTY STRINGS reference openblas system)

# motobalance_lapack_folders(<kind> <out>): the folders holding libblas.so.3 and liblapack.so.3 of
# one implementation, or a fatal error naming the Debian package when they are missing.
function(motobalance_lapack_folders kind out)
  set(lib /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE})
  if(kind STREQUAL "reference")
    set(folders ${lib}/lapack ${lib}/blas)
    set(package "liblapack3 and libblas3")
  elseif(kind STREQUAL "openblas")
    set(folders ${lib}/openblas-pthread)
    set(package "libopenblas0-pthread")
  else()
    message(FATAL_ERROR "MOTOBALANCE_LAPACK=${kind}: expected reference, openblas or system")
  endif()
  foreach(name liblapack.so.3 libblas.so.3)
    set(found "")
    foreach(f IN LISTS folders)
      if(EXISTS ${f}/${name})
        set(found ${f})
      endif()
    endforeach()
    if(NOT found)
      message(FATAL_ERROR "BLAS/LAPACK '${kind}': no ${name} in ${folders}; install ${package} "
                          "(scripts/deps.sh does), or configure with -DMOTOBALANCE_LAPACK=system")
    endif()
  endforeach()
  set(${out} ${folders} PARENT_SCOPE)
endfunction()

if(NOT MOTOBALANCE_LAPACK STREQUAL "system")
  motobalance_lapack_folders(${MOTOBALANCE_LAPACK} MOTOBALANCE_LAPACK_FOLDERS)
  # RUNPATH (new dtags), not RPATH: LD_LIBRARY_PATH must still be able to choose for one run.
  list(JOIN MOTOBALANCE_LAPACK_FOLDERS ":" _motobalance_runpath)
  set(CMAKE_BUILD_RPATH ${MOTOBALANCE_LAPACK_FOLDERS})
  set(CMAKE_INSTALL_RPATH ${MOTOBALANCE_LAPACK_FOLDERS})
  add_link_options(LINKER:--enable-new-dtags)
  # The programs call LAPACK through LAPACKE; the RUNPATH only reaches a library the program
  # itself needs, so the link must keep liblapack.so.3 and libblas.so.3 as direct dependencies.
  add_link_options(LINKER:--no-as-needed)
  message(STATUS "BLAS/LAPACK: ${MOTOBALANCE_LAPACK} (${_motobalance_runpath})")
else()
  message(STATUS "BLAS/LAPACK: the system's alternatives")
endif()
