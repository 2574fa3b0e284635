#!/usr/bin/env bash
# clang-tidy with the checks of .clang-tidy over the library, the program and the embedded layer
# (the files compile_commands.json of build-test lists under src/ and apps/; the embedded headers
# through the sources that include them). Exits non-zero on the first file with a finding.
# Usage: scripts/tidy.sh [FILE...]   (default: every source; needs a configured build-test)
set -euo pipefail
cd "$(dirname "$0")/.."
command -v clang-tidy > /dev/null || { echo "tidy: clang-tidy is not installed (apt-get install clang-tidy)" >&2; exit 2; }
[ -f build-test/compile_commands.json ] || { echo "tidy: configure build-test first (scripts/test.sh)" >&2; exit 2; }
if [ $# -eq 0 ]; then
  mapfile -t files < <(git ls-files 'src/*.cpp' 'apps/*.cpp')
else
  files=("$@")
fi
printf '%s\n' "${files[@]}" | xargs -P "$(nproc)" -n 1 clang-tidy -p build-test --quiet
