#!/usr/bin/env bash
# Instructions per step of the default transit averaged over realisations:
# one trajectory's count moves by +-13 % with the run (a run with fewer
# breaks crushes longer and has more ice nodes near the waterline, which
# the contact search tests), so two builds whose results differ are
# compared on the mean over N realisations (run.seed = 1..N with an initial
# edge offset in [0, 2 m), as `levelice ensemble` draws them), with its
# 95 % confidence interval.  Each realisation: the total of a run to T2
# less the total of a run to T1, over the steps between (callgrind-steps.sh).
#   usage: bash tools/bench/callgrind-seeds.sh LEVELICE_BINARY LABEL OUT.csv [N] [T1] [T2]
# Needs valgrind.  Runs two realisations at once; ~3 min per realisation.
set -euo pipefail
bin=$(realpath "$1") label=$2 out=$3 n=${4:-5} t1=${5:-20} t2=${6:-80}
cd "$(dirname "$0")/../.."
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
one() {   # seed -> "seed per_step"
  local seed=$1 totals=()
  for T in "$t1" "$t2"; do
    valgrind --tool=callgrind --callgrind-out-file=/dev/null "$bin" run scenes/transit.toml \
      --set run.duration="$T" --set run.steady_from=0 --set run.seed="$seed" \
      --set ice_sheet.edge_offset_range=2 --out "$tmp/run$seed" --force > /dev/null 2> "$tmp/log$seed"
    totals+=("$(grep 'refs:' "$tmp/log$seed" | awk '{gsub(",", "", $4); print $4}')")
  done
  local steps
  steps=$(python3 -c "import json; print(json.load(open('$tmp/run$seed/summary.json'))['steps'])")
  python3 -c "s=$steps; s1=round(s*$t1/$t2); print($seed, ($((totals[1])) - $((totals[0])))/(s - s1))"
}
for ((s = 1; s <= n; s += 2)); do
  one "$s" > "$tmp/res.$s" &
  if ((s + 1 <= n)); then one $((s + 1)) > "$tmp/res.$((s + 1))" & fi
  wait
done
[ -f "$out" ] || echo "version,case,t1_s,t2_s,realisations,instructions_per_step_mean,ci95,per_realisation" > "$out"
cat "$tmp"/res.* | python3 -c "
import sys, math
v = [float(l.split()[1]) for l in sys.stdin if l.strip()]
n = len(v); m = sum(v) / n
sd = math.sqrt(sum((x - m) ** 2 for x in v) / (n - 1)) if n > 1 else 0
t = {2: 12.71, 3: 4.30, 4: 3.18, 5: 2.78, 6: 2.57, 7: 2.45, 8: 2.36, 9: 2.31, 10: 2.26}.get(n, 2.0)
print('$label,transit-realisations,$t1,$t2,%d,%.0f,%.0f,%s' % (n, m, t * sd / math.sqrt(n), ' '.join('%.0f' % x for x in v)))
" >> "$out"
tail -1 "$out"
