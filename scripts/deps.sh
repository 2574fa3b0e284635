#!/usr/bin/env bash
# Installs the Debian packages motobalance needs, only those missing (idempotent). Run as root.
# Usage: scripts/deps.sh [build|test]   (test adds what the test suite needs)
set -euo pipefail
# BLAS/LAPACK: the programs load Debian's reference BLAS and LAPACK (libblas3, liblapack3), the
# same code on every x86-64 processor, whatever the system's alternatives point at (the build sets
# a RUNPATH: cmake/Dependencies.cmake, MOTOBALANCE_LAPACK).
need=(cmake g++ make pkg-config libeigen3-dev liblapacke-dev liblapack-dev liblapack3 libblas3 libcli11-dev
      libtomlplusplus-dev nlohmann-json3-dev libfmt-dev libssl-dev gnuplot-nox ccache)
if [[ "${1:-build}" == test ]]; then
  need+=(libgtest-dev libbenchmark-dev clang-format)
  # The test suite runs again under OpenBLAS (tests/CMakeLists.txt), so that no result depends on
  # one implementation's rounding. (Installing it makes OpenBLAS the system's default BLAS for
  # other programs, through Debian's alternatives; motobalance's programs keep the reference.)
  need+=(libopenblas0-pthread)
  # The JSON Schema validator of the JsonSchemas test (run by /usr/bin/python3).
  need+=(python3 python3-jsonschema)
  # The Cortex-M0+ checks (tests/target): the cross compiler, newlib's headers (the images link
  # only libgcc, so not libnewlib-arm-none-eabi's 370 MB of libraries), libstdc++'s headers (not the
  # 1.5 GB libstdc++-arm-none-eabi-newlib) and the emulator.
  need+=(gcc-arm-none-eabi libnewlib-dev libstdc++-arm-none-eabi-dev qemu-system-arm)
fi
missing=()
for p in "${need[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "motobalance: installing ${missing[*]}"
  if [[ $(id -u) -ne 0 ]]; then echo "motobalance: run as root to install packages" >&2; exit 1; fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
