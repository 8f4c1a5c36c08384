#!/usr/bin/env bash
# Installs the packages (if missing), builds, and runs the default scene
# (transit in level ice); writes out/transit/timeseries.csv and summary.json.
# A rerun replaces the previous results (--force).  Extra arguments go to
# `levelice run`.
#   usage: bash tools/run-default.sh
set -euo pipefail
cd "$(dirname "$0")/.."

bash tools/setup-debian.sh
bash tools/build.sh
if [ ! -x build/bin/levelice ]; then
  echo "run-default: build/bin/levelice was not built" >&2
  exit 1
fi
exec ./build/bin/levelice run --out out/transit --force "$@"
