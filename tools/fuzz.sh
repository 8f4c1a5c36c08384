#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan) in build-fuzz/ and runs
# each for SECONDS (default 60) from the seed corpus of tests/fuzz/corpus
# (copied: the committed corpus is never changed).  A finding stops the run
# with a non-zero exit; the crashing input is left in build-fuzz/findings/
# and named: turn it into a regression test (tests/fuzz/regressions/, run by
# the test suite) before fixing it.  Prints each target's executions.
#   usage: bash tools/fuzz.sh [SECONDS]     (CI: 60; longer by hand, e.g. 1800)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DLEVELICE_FUZZ=ON -DLEVELICE_BUILD_TESTS=OFF >/dev/null
cmake --build build-fuzz --target fuzz_scene fuzz_hull -j "$(nproc)"
mkdir -p build-fuzz/findings
status=0
for target in fuzz_scene fuzz_hull; do
  corpus=build-fuzz/corpus/${target#fuzz_}
  rm -rf "$corpus" && mkdir -p "$corpus"
  cp tests/fuzz/corpus/${target#fuzz_}/* "$corpus"/
  log=build-fuzz/$target.log
  if ASAN_OPTIONS=detect_leaks=1 build-fuzz/bin/$target -max_total_time="$seconds" -timeout=10 \
      -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix=build-fuzz/findings/$target- "$corpus" >"$log" 2>&1; then
    execs=$(grep -E '^stat::number_of_executed_units' "$log" | awk '{print $2}')
    echo "fuzz.sh: $target: no finding in ${seconds} s, $execs executions, corpus $(ls "$corpus" | wc -l) inputs"
  else
    status=1
    echo "fuzz.sh: $target: FINDING, see $log and build-fuzz/findings/:" >&2
    ls build-fuzz/findings/ >&2
    tail -30 "$log" >&2
  fi
done
exit $status
