#!/usr/bin/env bash
# Strong scaling of `mpirun -np P lucent normals` on this machine: the generated building
# (MPI_POINTS, default 10M, without normals), default radius. Rows: the plain binary (all
# threads), then mpirun P = 1 and P = 2 (--bind-to none, threads per rank = cores /
# ranks). Median of RUNS (3) wall times, the CPU time of all ranks together (user +
# system: the work, less disturbed than wall time on a shared machine) and the largest
# peak RSS of a rank (/usr/bin/time's maxrss: the mapped input's pages count too); every
# output is compared (cmp) with the plain one. MPI_BASELINE=OTHER_LUCENT adds its mpirun
# rows (an earlier build, side by side in the same run: there every rank reads the whole
# cloud). Usage: bench/mpi_normals_scaling.sh LUCENT
set -euo pipefail
lucent=$1
points=${MPI_POINTS:-10000000} runs=${RUNS:-3}
source "$(dirname "$0")/mpi_common.sh"
tmp=${TMPDIR:-/tmp}/lucent-bench-mpi-normals; mkdir -p "$tmp"
ply=$tmp/building-$points.ply
[ -f "$ply" ] || "$lucent" generate building --points "$points" -o "$ply" --quiet
cores=$(nproc)
echo "building $points points (no normals), default radius; median of $runs; $cores cores"
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
printf '%-40s %8s %8s %12s  %s\n' "run" "wall s" "CPU s" "peak RSS MB" "path (rank 0's summary)"

median() { sort -g | awk '{v[NR]=$1} END {print v[int((NR+1)/2)]}'; }
# run NAME OUTPUT CMD...: RUNS timings; each rank's peak RSS and CPU through /usr/bin/time.
run() {
  local name=$1 output=$2; shift 2
  local walls=() cpus=() rss=0
  for ((k = 0; k < runs; k++)); do
    rm -f "$tmp"/rss.* "$output"
    local start end
    start=$(date +%s.%N)
    "$@" > "$tmp/summary" 2> "$tmp/log"
    end=$(date +%s.%N)
    walls+=("$(awk -v a="$start" -v b="$end" 'BEGIN {print b - a}')")
    for f in "$tmp"/rss.*; do [ -f "$f" ] && rss=$(awk -v a="$rss" '{print ($1 > a ? $1 : a)}' "$f"); done
    cpus+=("$(cat "$tmp"/rss.* | awk '{s += $2 + $3} END {print s}')")
  done
  local path
  path=$(head -1 "$tmp/summary" | grep -o '(out of core[^)]*)' || echo "(whole cloud in core)")
  printf '%-40s %8.2f %8.2f %12.0f  %s\n' "$name" "$(printf '%s\n' "${walls[@]}" | median)" \
    "$(printf '%s\n' "${cpus[@]}" | median)" "$((rss / 1024))" "$path"
  [ "$output" = "$tmp/plain.ply" ] || cmp "$tmp/plain.ply" "$output" || { echo "FAIL: $name: output differs" >&2; exit 1; }
  [ "$output" = "$tmp/plain.ply" ] || rm -f "$output"
}
timed() { /usr/bin/time -f "%M %U %S" -o "$tmp/rss.${OMPI_COMM_WORLD_RANK:-0}" "$@"; }
export -f timed
export tmp
run "plain, $cores threads" "$tmp/plain.ply" bash -c 'timed "$0" "$@"' "$lucent" normals "$ply" -o "$tmp/plain.ply" -q
for p in 1 2; do
  t=$((cores / p)); [ $t -lt 1 ] && t=1
  for binary in "$lucent" ${MPI_BASELINE:+"$MPI_BASELINE"}; do
    label=""; [ "$binary" = "$lucent" ] || label="baseline "
    run "${label}mpirun -np $p ($t thread$([ $t -gt 1 ] && echo s) per rank)" "$tmp/mpi-$p.ply" \
      "${mpi[@]}" -np $p bash -c 'timed "$0" "$@"' "$binary" normals "$ply" -o "$tmp/mpi-$p.ply" -q
  done
done
rm -f "$tmp/plain.ply"
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
