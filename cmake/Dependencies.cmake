# Third-party dependencies, all Debian packages (scripts/deps.sh installs them).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
find_package(LAPACK REQUIRED)

# LAPACK(E) as one internal interface target: only the numerics layers link it.
add_library(motobalance_lapack INTERFACE)
target_link_libraries(motobalance_lapack INTERFACE PkgConfig::LAPACKE ${LAPACK_LIBRARIES})
