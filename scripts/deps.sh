#!/usr/bin/env bash
# Installs the Debian packages motobalance needs, only those missing (idempotent). Run as root.
# Usage: scripts/deps.sh [build|test]   (test adds what the test suite needs)
set -euo pipefail
need=(cmake g++ make pkg-config libeigen3-dev liblapacke-dev liblapack-dev libcli11-dev
      libtomlplusplus-dev nlohmann-json3-dev libfmt-dev gnuplot-nox ccache)
if [[ "${1:-build}" == test ]]; then
  need+=(libgtest-dev libbenchmark-dev clang-format)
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
