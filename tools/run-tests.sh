#!/usr/bin/env bash
# Installs the packages (if missing), builds, runs the whole test suite, then
# tests the installed package from a user's project (tools/test-consumer.sh).
# Exits non-zero if any fails.  (The sanitizer suite, tools/test-sanitized.sh,
# and the fuzzers, tools/fuzz.sh, are separate commands: not yet in CI.)
#   usage: bash tools/run-tests.sh
set -euo pipefail
cd "$(dirname "$0")/.."

bash tools/setup-debian.sh
bash tools/build.sh
ctest --test-dir build --output-on-failure -j2
bash tools/test-consumer.sh
