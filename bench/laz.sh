#!/usr/bin/env bash
# LAZ throughput: generates the building (LAZ_POINTS, default 10,000,000) once in
# $TMPDIR/lucent_laz_bench, then runs lucent_laz_bench (decode to records and to
# columns, encode; 1 and 2 threads; median of LAZ_REPS, default 5) and prints points/s
# and the 2-thread scaling. Not part of CI. Usage: bench/laz.sh [build-dir]
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
points="${LAZ_POINTS:-10000000}"
reps="${LAZ_REPS:-5}"
dir="${TMPDIR:-/tmp}/lucent_laz_bench"
mkdir -p "$dir"
source="$dir/building_${points}.ply"
[ -f "$source" ] || "$build/apps/lucent/lucent" generate building --points "$points" -o "$source" -q
LUCENT_LAZ_BENCH_SOURCE="$source" "$build/bench/io/lucent_laz_bench" --benchmark_repetitions="$reps" \
  --benchmark_report_aggregates_only=true --benchmark_format=console 2>&1 | tee "$dir/last.txt" |
  awk '/_median/ { name=$1; sub(/_median/, "", name);
         for (i = 1; i <= NF; i++) if ($i ~ /items_per_second=/) { v=$i; sub(/items_per_second=/, "", v); sub(/\/s$/, "", v); }
         print name, v; rate[name]=v }
       END { for (k in rate) if (k ~ /threads:2/) { o=k; sub(/threads:2/, "threads:1", o);
               if (o in rate) printf "scaling %s: %.2fx\n", o, to_num(rate[k]) / to_num(rate[o]) } }
       function to_num(s) { m = 1; if (s ~ /k$/) m = 1e3; if (s ~ /M$/) m = 1e6; if (s ~ /G$/) m = 1e9; sub(/[kMG]$/, "", s); return s * m }'
