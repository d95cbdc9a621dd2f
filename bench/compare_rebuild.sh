#!/usr/bin/env bash
# The rebuild figure side by side with its baseline, in one run on one file:
#   bench_rebuild         SqliteExperienceStore::Open + RebuildModel over 1,000,000
#                         executions (median of 9 repetitions, wall time);
#   sqlite3 (the CLI)     the same aggregation as one GROUP BY over the same file: per
#                         signature_id, context_id and outcome, count(*), the count of
#                         measured durations, and the sum and sum of squares of
#                         ln(max(duration_s, 1e-6)) (the store's LogDuration; NULL
#                         durations skipped, as the rebuild skips them), output to
#                         /dev/null, timed over RUNS runs (median) after one warm-up.
# The issue's target: the rebuild at least 3x faster than sqlite3. Timings are
# reported, never asserted: the exit status is 0 whenever both sides ran.
#
# Usage: bench/compare_rebuild.sh BUILD_DIR [RUNS]   (RUNS defaults to 5)
# Environment: SELFASSESS_REBUILD_DB, the database file (default
# /tmp/selfassess-bench/rebuild-1m.db; bench_rebuild makes it when it is missing or
# does not hold exactly 1,000,000 executions).
#
# Besides the readable report, prints lines "SUMMARY|figure|median|target|verdict" that
# scripts/run-benchmarks copies into its table.
set -euo pipefail

if [ $# -lt 1 ] || [ $# -gt 2 ]; then
  echo "usage: $0 BUILD_DIR [RUNS]" >&2
  exit 2
fi
build_dir=$1
runs=${2:-5}
database=${SELFASSESS_REBUILD_DB:-/tmp/selfassess-bench/rebuild-1m.db}
bench="$build_dir/bench/bench_rebuild"

if [ ! -x "$bench" ]; then
  echo "compare_rebuild: $bench is not built (cmake --build $build_dir --target bench_rebuild)" >&2
  exit 1
fi
if ! command -v sqlite3 >/dev/null 2>&1; then
  echo "compare_rebuild: the sqlite3 command is not installed (Debian package sqlite3)" >&2
  exit 1
fi
case $runs in
  '' | *[!0-9]* | 0) echo "compare_rebuild: RUNS must be a positive integer, got '$runs'" >&2; exit 2 ;;
esac

scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

# The median of the numbers on stdin, one per line.
median() {
  sort -g | awk '{ v[NR] = $1 } END {
    if (NR == 0) exit 1
    if (NR % 2) printf "%.6g\n", v[(NR + 1) / 2]; else printf "%.6g\n", (v[NR / 2] + v[NR / 2 + 1]) / 2 }'
}

# The median aggregate of benchmark PREFIX in a Google Benchmark JSON file, as
# "real_time cpu_time time_unit" (the format writes one field per line).
benchmark_median() {
  awk -v want="$2/" '
    /^ *"name":/ { name = $2; gsub(/[",]/, "", name); aggregate = "" }
    /^ *"aggregate_name":/ { aggregate = $2; gsub(/[",]/, "", aggregate) }
    /^ *"real_time":/ { real = $2; sub(/,$/, "", real) }
    /^ *"cpu_time":/ { cpu = $2; sub(/,$/, "", cpu) }
    /^ *"time_unit":/ {
      unit = $2; gsub(/[",]/, "", unit)
      if (aggregate == "median" && index(name, want) == 1) { printf "%.6g %.6g %s\n", real, cpu, unit; exit }
    }' "$1"
}

# "wall_ms cpu_ms" of one sqlite3 run of the query ($@ are extra sqlite3 options); cpu
# is the process's user + system time (bash's time keyword), robust to a loaded machine.
time_sqlite3_ms() {
  local TIMEFORMAT='%3R %3U %3S' timing
  if ! timing=$({ time sqlite3 "$@" "$database" "$query;" >/dev/null 2>"$scratch/sqlite3.err"; } 2>&1); then
    echo "compare_rebuild: sqlite3 failed on $database:" >&2
    cat "$scratch/sqlite3.err" >&2
    exit 1
  fi
  awk -v t="$timing" 'BEGIN { split(t, f, " "); printf "%.1f %.1f\n", f[1] * 1000, (f[2] + f[3]) * 1000 }'
}

# Debian's sqlite3 3.40 CLI is built with the math functions; fall back to the same scan
# and aggregation without the logarithm when it is not.
if [ "$(sqlite3 :memory: 'SELECT ln(1.0);' 2>/dev/null || true)" = "0.0" ]; then
  value="ln(max(duration_s, 1e-6))"
  note="sqlite3 has ln(): the GROUP BY aggregates ln(duration_s) exactly as the rebuild does"
else
  value="duration_s"
  note="sqlite3 lacks ln() (no math functions): the GROUP BY sums duration_s and its square instead (same scan and grouping, no logarithm), so the baseline is slightly flattered"
fi
query="SELECT signature_id, context_id, outcome, count(*), count(l), sum(l), sum(l * l)
       FROM (SELECT signature_id, context_id, outcome, $value AS l FROM executions)
       GROUP BY signature_id, context_id, outcome"

echo "== compare_rebuild: $database"
echo "   $note"

# The sqlite3 command on the same file, plain and with the store's mmap_size (to show
# how much of the gap memory mapping explains): one warm-up, then RUNS timed runs of
# each, half before and half after the bench so that a change in the machine's load
# during the run (it is shared) falls on both sides.
plain=()
plain_cpu=()
mapped=()
time_sqlite3() {
  local wall cpu
  read -r wall cpu < <(time_sqlite3_ms)
  plain+=("$wall")
  plain_cpu+=("$cpu")
  read -r wall cpu < <(time_sqlite3_ms -cmd 'PRAGMA mmap_size = 1073741824')
  mapped+=("$wall")
}
# bench_rebuild with no benchmark selected: (re)makes the file unless it holds exactly
# 1,000,000 executions, and warms the page cache for both sides.
"$bench" --rebuild_db="$database" --benchmark_filter='^$' >/dev/null 2>"$scratch/prepare.err" || {
  cat "$scratch/prepare.err" >&2
  exit 1
}
grep -v 'Failed to match any benchmarks' "$scratch/prepare.err" >&2 || true
time_sqlite3_ms >/dev/null
for _ in $(seq $(((runs + 1) / 2))); do time_sqlite3; done
"$bench" --rebuild_db="$database" --benchmark_filter='BM_OpenAndRebuild' \
  --benchmark_out="$scratch/rebuild.json" --benchmark_out_format=json
read -r rebuild_real rebuild_cpu rebuild_unit < <(benchmark_median "$scratch/rebuild.json" BM_OpenAndRebuild) || {
  echo "compare_rebuild: no median in bench_rebuild's output" >&2
  exit 1
}
if [ "$rebuild_unit" != ms ]; then
  echo "compare_rebuild: expected bench_rebuild to report ms, got $rebuild_unit" >&2
  exit 1
fi
rows=$(sqlite3 "$database" 'SELECT count(*) FROM executions;')
groups=$(sqlite3 "$database" "SELECT count(*) FROM ($query);" | tr -d ' ')

for _ in $(seq $((runs / 2))); do time_sqlite3; done
sqlite_ms=$(printf '%s\n' "${plain[@]}" | median)
sqlite_cpu_ms=$(printf '%s\n' "${plain_cpu[@]}" | median)
sqlite_mmap_ms=$(printf '%s\n' "${mapped[@]}" | median)

whole_ms() { awk -v x="$1" 'BEGIN { printf "%.0f", x }'; }
ratio_of() { awk -v s="$1" -v r="$2" 'BEGIN { printf "%.2f", s / r }'; }
ratio=$(ratio_of "$sqlite_ms" "$rebuild_real")
ratio_cpu=$(ratio_of "$sqlite_cpu_ms" "$rebuild_cpu")
ratio_mmap=$(ratio_of "$sqlite_mmap_ms" "$rebuild_real")
verdict=$(awk -v wall="$ratio" -v cpu="$ratio_cpu" 'BEGIN {
  print (wall >= 3.0) ? "meets" : (cpu >= 3.0) ? "meets on cpu time only" : "misses" }')

echo
echo "rows in executions:                 $rows ($groups signature x context x outcome groups)"
echo "Open + RebuildModel (median of 9):  $rebuild_real ms wall, $rebuild_cpu ms cpu"
echo "sqlite3 GROUP BY (median of $runs):     $sqlite_ms ms wall, $sqlite_cpu_ms ms cpu   [wall: ${plain[*]}]"
echo "sqlite3 GROUP BY, mmap (median):    $sqlite_mmap_ms ms wall   [wall: ${mapped[*]}]"
echo "ratio sqlite3 / rebuild:            ${ratio}x wall, ${ratio_cpu}x cpu (target >= 3x: $verdict); wall with mmap ${ratio_mmap}x"
echo "load average at the end:            $(cut -d' ' -f1-3 /proc/loadavg)"

echo "SUMMARY|rebuild 1M executions: Open + RebuildModel (wall)|$(whole_ms "$rebuild_real") ms (cpu $(whole_ms "$rebuild_cpu"))|-|info"
echo "SUMMARY|sqlite3 CLI GROUP BY on the same file (wall, $runs runs)|$(whole_ms "$sqlite_ms") ms (cpu $(whole_ms "$sqlite_cpu_ms"))|-|info"
echo "SUMMARY|rebuild speed-up over sqlite3 GROUP BY (wall; cpu)|${ratio}x (cpu ${ratio_cpu}x)|>= 3x|$verdict"
echo "SUMMARY|  same, sqlite3 with the store's mmap_size (wall)|${ratio_mmap}x|-|info"
