#!/usr/bin/env bash
# Real-time factor of the default transit (`levelice run scenes/transit.toml`,
# its time series and summary written) on one core, measured in the same run
# as a baseline whose code does not change: the same command with the
# levelice of an older commit (default d949873, the start of issue 20), each
# with its own scene file.  The two alternate, pinned to one core, so the
# machine's speed of the day reads off the baseline's figure and the ratio
# does not depend on it (docs/benchmarks/README.md).
#   usage: bash tools/bench/realtime.sh [--baseline COMMIT] [--repeat N] [--cpu K]
#                                       [--bin LEVELICE] [--csv F] [--note TEXT]
# The baseline is built once into ${LEVELICE_BASELINE_CACHE:-/tmp/levelice-baseline}/COMMIT
# (a few minutes); --bin defaults to build/bin/levelice (tools/build.sh builds it).
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD

baseline=d949873 repeat=5 cpu=0 bin=build/bin/levelice csv="" note=""
while [ $# -gt 0 ]; do
  case $1 in
    --baseline) baseline=$2; shift 2 ;;
    --repeat) repeat=$2; shift 2 ;;
    --cpu) cpu=$2; shift 2 ;;
    --bin) bin=$2; shift 2 ;;
    --csv) csv=$2; shift 2 ;;
    --note) note=$2; shift 2 ;;
    *) echo "realtime.sh: unknown option '$1' (allowed: --baseline COMMIT, --repeat N, --cpu K, --bin LEVELICE, --csv F, --note TEXT)" >&2; exit 2 ;;
  esac
done
case $repeat in ''|*[!0-9]*|0) echo "realtime.sh: --repeat must be a whole number >= 1, not '$repeat'" >&2; exit 2 ;; esac
commit=$(git rev-parse --verify --quiet "$baseline^{commit}") ||
  { echo "realtime.sh: --baseline '$baseline' is not a commit of this repository" >&2; exit 2; }
short=${commit:0:7}
[ "$bin" != build/bin/levelice ] || bash tools/build.sh > /dev/null
[ -x "$bin" ] || { echo "realtime.sh: --bin '$bin' is not an executable" >&2; exit 2; }
if [ "$bin" = build/bin/levelice ]; then
  current=$(git rev-parse --short HEAD)$(git diff --quiet HEAD -- . ':!docs' || echo "+changes")
else
  current=$(basename "$bin")
fi

# the baseline's tree and build, kept between runs
cache=${LEVELICE_BASELINE_CACHE:-/tmp/levelice-baseline}/$short
if [ ! -x "$cache/build/bin/levelice" ]; then
  echo "realtime.sh: building the baseline $short in $cache (once)"
  rm -rf "$cache"
  mkdir -p "$cache/src"
  git archive "$commit" | tar -x -C "$cache/src"
  cmake -S "$cache/src" -B "$cache/build" -G Ninja -DCMAKE_BUILD_TYPE=Release > "$cache/configure.log"
  cmake --build "$cache/build" --target levelice -j "$(nproc)" > "$cache/build.log"
  mkdir -p "$cache/bin" && cp "$cache/build/bin/levelice" "$cache/bin/"
fi

tmp=$(mktemp -d /tmp/levelice-realtime.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
echo "realtime.sh: $(nproc) cores, pinned to core $cpu; load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "realtime.sh: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //')"

# one run: prints the run's real-time factor and its dt (summary.json)
one() {  # label binary scene
  local out="$tmp/$1"
  taskset -c "$cpu" "$2" run "$3" --out "$out" --force > /dev/null
  python3 -c "import json; s = json.load(open('$out/summary.json')); print('%.6g %d %.6g' % (s['real_time_factor'], s['steps'], s['simulated_time_s']))"
}
for ((i = 1; i <= repeat; ++i)); do
  read -r b_rtf b_steps b_sim < <(one base "$cache/build/bin/levelice" "$cache/src/scenes/transit.toml")
  read -r c_rtf c_steps c_sim < <(one current "$bin" scenes/transit.toml)
  echo "  round $i: baseline $short ${b_rtf}x ($b_steps steps), current $current ${c_rtf}x ($c_steps steps)"
  echo "$b_rtf $c_rtf $b_steps $c_steps $b_sim $c_sim" >> "$tmp/rounds"
done
echo "realtime.sh: load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
python3 - "$tmp/rounds" "$short" "$current" "$csv" "$note" "$cpu" "$(cut -d' ' -f1-3 /proc/loadavg)" <<'EOF'
import datetime, os, statistics, sys
rows = [list(map(float, l.split())) for l in open(sys.argv[1])]
short, current, csv, note, cpu, load = sys.argv[2:8]
b = statistics.median(r[0] for r in rows)
c = statistics.median(r[1] for r in rows)
ratios = sorted(r[1] / r[0] for r in rows)
print("realtime.sh: median of %d rounds: baseline %s %.1fx real time, current %s %.1fx; "
      "current / baseline %.2f (per round %.2f-%.2f)" % (len(rows), short, b, current, c, c / b, ratios[0], ratios[-1]))
print("realtime.sh: the default transit at 1000x real time would be %.2f times the baseline; "
      "on this machine today it is %.2f times" % (1000.0 / b, c / b))
if csv:
    new = not os.path.exists(csv)
    with open(csv, "a") as f:
        if new:
            f.write("date,baseline,current,rounds,cpu,load_after,baseline_rtf,current_rtf,ratio,ratio_min,ratio_max,"
                    "baseline_steps,current_steps,simulated_s,note\n")
        f.write("%s,%s,%s,%d,%s,%s,%.1f,%.1f,%.3f,%.3f,%.3f,%d,%d,%g,%s\n" % (
            datetime.datetime.utcnow().strftime("%Y-%m-%dT%H:%M"), short, current, len(rows), cpu,
            load.replace(" ", "/"), b, c, c / b, ratios[0], ratios[-1], rows[0][2], rows[0][3], rows[0][5],
            note.replace(",", ";")))
EOF
