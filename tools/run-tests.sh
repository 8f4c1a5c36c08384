#!/usr/bin/env bash
# Installs the packages (if missing), builds, and runs the whole test suite.
# Exits with ctest's status.
#   usage: bash tools/run-tests.sh
set -euo pipefail
cd "$(dirname "$0")/.."

bash tools/setup-debian.sh
bash tools/build.sh
exec ctest --test-dir build --output-on-failure -j2
