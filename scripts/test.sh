#!/usr/bin/env bash
# Install what is missing, build everything warning-free, and run the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/deps.sh test
cmake -S . -B build-test -DCMAKE_BUILD_TYPE=Release -DMOTOBALANCE_BUILD_TESTS=ON > /dev/null
cmake --build build-test -j"$(nproc)"
ctest --test-dir build-test --output-on-failure -j"$(nproc)"
