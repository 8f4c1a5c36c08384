#!/usr/bin/env bash
# Configures and builds levelice in build/ (Ninja, Release) with all cores.
# Safe to rerun: an up-to-date build does nothing.
#   usage: bash tools/build.sh
set -euo pipefail
cd "$(dirname "$0")/.."

# build/ configured earlier with another generator: cmake would refuse to
# reconfigure it, so drop the cache (the build tree is regenerated).
if [ -f build/CMakeCache.txt ] && ! grep -q '^CMAKE_GENERATOR:INTERNAL=Ninja$' build/CMakeCache.txt; then
  echo "build.sh: build/ was configured with another generator; reconfiguring it with Ninja"
  rm -rf build/CMakeCache.txt build/CMakeFiles
fi

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$(nproc)"
