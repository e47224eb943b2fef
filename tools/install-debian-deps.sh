#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs the Debian 12 packages granulartriax needs that are missing; the one list of them.
# Run as root (or with sudo). Does nothing when everything is there.
set -euo pipefail
packages=(
  g++ cmake ninja-build       # compiler and build (CMake 3.25 on Debian 12)
  libeigen3-dev               # Eigen 3.4: the library's one required dependency
  libcgal-dev                 # CGAL 5.5: the optional `strain` component
  catch2                      # Catch2 2.13: the tests
  libbenchmark-dev            # Google Benchmark 1.7: bench/
  libtomlplusplus-dev libcli11-dev  # toml++ 3 and CLI11 2: the command-line tool
  python3-matplotlib          # figures
  clang libclang-rt-14-dev    # clang++ 14 and its libFuzzer (-fsanitize=fuzzer): the fuzz preset, fuzz/
  libomp-14-dev               # LLVM OpenMP with Archer (ThreadSanitizer-aware OpenMP): the tsan preset
  clang-format                # clang-format 14: the layout of the C++ files, checked by tools/check-format.sh
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "installing: ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
