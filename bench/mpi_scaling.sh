#!/usr/bin/env bash
# Strong scaling of `mpirun -np P lucent render` on this machine: the generated building
# (MPI_POINTS, default 5M, with normals) at 1920x1080, L_R = 100, default opacity. Rows:
# the plain binary at 1 and all threads, then mpirun P = 1 and P = 2 (--bind-to none,
# threads per rank = cores / ranks). Median of RUNS (3) wall times, with the prepare and
# render times from rank 0's summary, the CPU time of all ranks together (user + system:
# the work, less disturbed than wall time on a shared machine) and the largest peak RSS of
# a rank; every image is compared (cmp) with the plain one. MPI_BASELINE=OTHER_LUCENT adds
# its mpirun rows (an earlier build, side by side in the same run). Each rank's notes
# say which path it took (streamed: ranks never hold the cloud; or the whole cloud on
# every rank). Usage: bench/mpi_scaling.sh LUCENT
set -euo pipefail
lucent=$1
points=${MPI_POINTS:-5000000} runs=${RUNS:-3}
source "$(dirname "$0")/mpi_common.sh"
tmp=${TMPDIR:-/tmp}/lucent-bench-mpi; mkdir -p "$tmp"
ply=$tmp/building-$points.ply
[ -f "$ply" ] || "$lucent" generate building --points "$points" --normals -o "$ply" --quiet
view=(--size 1920x1080 --repeat 100)
cores=$(nproc)
echo "building $points points (with normals), 1920x1080, L_R = 100, opacity 0.25; median of $runs; $cores cores"
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
printf '%-34s %8s %9s %9s %8s %8s %12s\n' "run" "wall s" "prepare s" "render s" "(sums s)" "CPU s" "peak RSS MB"

median() { sort -g | awk '{v[NR]=$1} END {print v[int((NR+1)/2)]}'; }
# run NAME IMAGE CMD...: RUNS timings; each rank's peak RSS through /usr/bin/time.
run() {
  local name=$1 image=$2; shift 2
  local walls=() prepares=() renders=() sums=() cpus=() rss=0
  for ((k = 0; k < runs; k++)); do
    rm -f "$tmp"/rss.*
    local start end
    start=$(date +%s.%N)
    "$@" 2> "$tmp/log"
    end=$(date +%s.%N)
    walls+=("$(awk -v a="$start" -v b="$end" 'BEGIN {print b - a}')")
    prepares+=("$(sed -n 's/.*prepared in \([0-9.]*\) s.*/\1/p' "$tmp/log")")
    renders+=("$(sed -n 's/.*rendered in \([0-9.]*\) s.*/\1/p' "$tmp/log")")
    sums+=("$(sed -n 's/.*sums added on rank 0 in \([0-9.]*\) s.*/\1/p' "$tmp/log")")
    for f in "$tmp"/rss.*; do [ -f "$f" ] && rss=$(awk -v a="$rss" '{print ($1 > a ? $1 : a)}' "$f"); done
    cpus+=("$(cat "$tmp"/rss.* | awk '{s += $2 + $3} END {print s}')")
  done
  printf '%-34s %8.2f %9.2f %9.2f %8s %8.2f %12.0f\n' "$name" "$(printf '%s\n' "${walls[@]}" | median)" \
    "$(printf '%s\n' "${prepares[@]}" | median)" "$(printf '%s\n' "${renders[@]}" | median)" \
    "$(printf '%s\n' "${sums[@]}" | median)" \
    "$(printf '%s\n' "${cpus[@]}" | median)" "$((rss / 1024))"
  [ "$image" = "$tmp/plain.pfm" ] || cmp "$tmp/plain.pfm" "$image" || { echo "FAIL: $name: image differs" >&2; exit 1; }
}
timed() { /usr/bin/time -f "%M %U %S" -o "$tmp/rss.${OMPI_COMM_WORLD_RANK:-0}" "$@"; }
export -f timed
export tmp
run "plain, 1 thread" "$tmp/plain.pfm" bash -c 'timed "$0" "$@"' "$lucent" render "$ply" -o "$tmp/plain.pfm" "${view[@]}" --threads 1
run "plain, $cores threads" "$tmp/plain-all.pfm" bash -c 'timed "$0" "$@"' "$lucent" render "$ply" -o "$tmp/plain-all.pfm" "${view[@]}"
for p in 1 2; do
  t=$((cores / p)); [ $t -lt 1 ] && t=1
  for binary in "$lucent" ${MPI_BASELINE:+"$MPI_BASELINE"}; do
    label=""; [ "$binary" = "$lucent" ] || label="baseline "
    run "${label}mpirun -np $p ($t thread$([ $t -gt 1 ] && echo s) per rank)" "$tmp/mpi-$p.pfm" \
      "${mpi[@]}" -np $p bash -c 'timed "$0" "$@"' "$binary" render "$ply" -o "$tmp/mpi-$p.pfm" "${view[@]}"
    grep -o "every rank [a-z ]*" "$tmp/log" | head -1 | sed 's/^/    /'
  done
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
