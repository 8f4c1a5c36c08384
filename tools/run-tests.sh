#!/usr/bin/env bash
# Installs the packages (if missing), builds, runs the whole test suite, then
# tests the installed package from a user's project (tools/test-consumer.sh),
# the suite again under AddressSanitizer + UBSan (tools/test-sanitized.sh),
# and the fuzzers for 60 s each (tools/fuzz.sh).  Exits non-zero if any fails.
#   usage: bash tools/run-tests.sh
set -euo pipefail
cd "$(dirname "$0")/.."

bash tools/setup-debian.sh
bash tools/build.sh
ctest --test-dir build --output-on-failure -j2
bash tools/test-consumer.sh
bash tools/test-sanitized.sh
bash tools/fuzz.sh 60
