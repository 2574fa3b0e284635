#!/usr/bin/env bash
# Install what is missing, build everything warning-free, and run the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/deps.sh test
# ccache keeps compiled objects between builds; paths inside the checkout are hashed relative to it,
# so another clone of the same sources reuses them.
export CCACHE_BASEDIR="$PWD"
cmake -S . -B build-test -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DMOTOBALANCE_BUILD_TESTS=ON > /dev/null
cmake --build build-test -j"$(nproc)"
ctest --test-dir build-test --output-on-failure -j"$(nproc)"
