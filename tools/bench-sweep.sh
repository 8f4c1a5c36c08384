#!/usr/bin/env bash
# Benchmarks the parallel sweep: the same small h-v sweep (4 thicknesses, 20 s
# simulated each, the steady rule switched off so that every point does the
# same work) with --jobs 1 and --jobs 2, alternated REPEAT times (default 1).
# Prints the wall times, their ratio (target <= 0.6 on 2 free cores), the
# machine's load average before and after (a loaded machine inflates the
# --jobs 2 time: read the ratio with the load), and checks that both wrote the
# same hv.csv.
#   usage: bash tools/bench-sweep.sh [path/to/levelice]     (REPEAT=3 bash tools/bench-sweep.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/bin/levelice}
repeat=${REPEAT:-1}
[ -x "$bin" ] || { echo "bench-sweep: $bin not found; build first (bash tools/build.sh)" >&2; exit 1; }
out=$(mktemp -d /tmp/levelice-bench-sweep.XXXXXX)
trap 'rm -rf "$out"' EXIT
args=(hv scenes/transit.toml --thickness 0.4:0.7:0.1 --window 5 --windows 2 --tolerance 1e-9 --max-time 20 --no-plot)

now() { date +%s.%N; }
calc() { awk "BEGIN { print $1 }"; }
load() { cut -d' ' -f1-3 /proc/loadavg; }

echo "bench-sweep: $(nproc) hardware threads; load average (1, 5, 15 min) before: $(load)"
t1=0; t2=0
for i in $(seq "$repeat"); do
  for jobs in 1 2; do
    rm -rf "$out/j$jobs"
    s=$(now)
    "$bin" "${args[@]}" --jobs "$jobs" --out "$out/j$jobs" >/dev/null
    e=$(now)
    w=$(calc "$e - $s")
    printf 'bench-sweep: run %d --jobs %d: %.2f s wall (load now %s)\n' "$i" "$jobs" "$w" "$(load)"
    if [ "$jobs" = 1 ]; then t1=$(calc "$t1 + $w"); else t2=$(calc "$t2 + $w"); fi
  done
done
cmp -s "$out/j1/hv.csv" "$out/j2/hv.csv" || { echo "bench-sweep: --jobs 1 and --jobs 2 wrote different hv.csv" >&2; exit 1; }
ratio=$(calc "$t2 / $t1")
printf 'bench-sweep: --jobs 1 %.2f s, --jobs 2 %.2f s (sums over %d runs): ratio %.3f (target <= 0.6); same hv.csv\n' \
  "$t1" "$t2" "$repeat" "$ratio"
echo "bench-sweep: load average after: $(load)"
