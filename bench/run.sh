#!/usr/bin/env bash
# Prints the figures we report. Usage: bench/run.sh [render|render-e2e|python|viewer|mpi|all] [sizes]
#   render      Google Benchmark: SPBR L_R=100 vs one opaque z-buffer pass, 1920x1080,
#               same points, shading and splats (sizes: LUCENT_BENCH_POINTS, default 1M,10M);
#               then the real L_R=100 pass beside its ceiling (bare projection, 1-pixel
#               packed min-store) on the same draws of the generated building, natural
#               density and opacity 0.25, with the ratio per draw (LUCENT_BENCH_SIZE); and
#               on the files of RENDER_FILES at natural density, 1920x1080 and 1280x720
#   render-e2e  lucent generate building -> lucent render 1920x1080 L_R=100, time and
#               peak RSS per stage via /usr/bin/time, then the preparation stage by stage
#               (sizes: E2E_POINTS, default 10000000); then each preparation step in memory
#               (bench/spbr/PrepareBench: default radius, density grid and estimate with its
#               cell and sparse-fallback counts, splat buffer; median of 3)
#   out-of-core lucent generate (streamed) -> render in core and with --memory 2G (out of
#               core), 1920x1080 L_R=100, default opacity: time, peak RSS, the out-of-core
#               run's peak anonymous memory, its ratio to in core, the images cmp'd
#               (OOC_POINTS, default 100000000; OOC_MEMORY, default 2G; OOC_RUNS, default 3)
#   out-of-core-1b  the 1B pipeline of issue 12 on one disk, deleting as it goes: generate
#               the building without normals (streamed, ~16 GB), lucent normals out of core
#               (~28 GB out), delete the input, render it out of core 1920x1080 L_R=100 (its
#               temporary file of drawn points, 28 B each, beside the output), delete it;
#               wall time, peak RSS and the out-of-core peak anonymous memory of every stage,
#               under nice -n 10. Checks the free disk first (OOC1B_POINTS, default 1e9;
#               OOC1B_MEMORY, default 20G; OOC1B_DIR, default $TMPDIR/lucent-bench-1b)
#   analysis    the orientation pass (sample, clusters, up, planes) next to the normal pass,
#               on the scanned-building-like cloud (LUCENT_BENCH_POINTS, default 1M,10M)
#   viewer      the viewer's two back ends at 1280x720, L_R=100: a converged frame and a
#               frame while moving (1 or 5 subsets + resolve), CPU renderer and GL renderer
#               (llvmpipe without a GPU); items/s = points/s (LUCENT_BENCH_POINTS, LUCENT_BENCH_SIZE)
#   laz         LAZ decode beside npm laz-perf (Node) on a >= 10M-point format-3 file and a
#               format-7 copy of the generated building, scaling 1 -> 2 threads, read into
#               columns, render's layers only, encode speed (bench/laz_vs_lazperf.sh; RUNS,
#               POINTS, BASELINE = an older lucent_laz_vs_lazperf_bench to compare)
#   python      Python (lucent.render) vs `lucent render` on a real scan, and a prepared
#               cloud's re-render with another light (bench/python/render_vs_cli.py)
#   mpi         strong scaling of mpirun -np 1, 2 lucent render beside the plain binary at
#               1 and all threads, the 5M building at 1920x1080, L_R = 100, median of 3,
#               images compared (bench/mpi_scaling.sh; MPI_POINTS, RUNS)
#   viewer-window  the real window under Xvfb, both back ends: orbit 60 frames, then
#               converge (`lucent view --auto-actions timing`); sizes: E2E_POINTS
# Threads: all cores unless OMP_NUM_THREADS is set. Builds first if needed.
set -euo pipefail
cd "$(dirname "$0")/.."
what=${1:-all}
[ -x build/apps/lucent/lucent ] || bash scripts/build.sh > /dev/null
command -v /usr/bin/time > /dev/null || { apt-get install -y -qq time > /dev/null; }
lucent=build/apps/lucent/lucent
threads=${OMP_NUM_THREADS:-$(nproc)}
echo "machine: $(nproc) cores, $(free -g | awk '/Mem:/ {print $2}') GiB; threads: $threads; $(date -u +%FT%TZ)"

if [[ $what == render || $what == all ]]; then
  echo "== SPBR (L_R = 100) vs one opaque pass, 1920x1080; median of 5"
  build/bench/render_cpu/lucent_render_cpu_bench --benchmark_repetitions=5 \
    --benchmark_report_aggregates_only=true --benchmark_filter='Opaque|Spbr' 2>/dev/null |
    awk '/_median/ {print; t[$1]=$2} END {
      for (k in t) if (k ~ /Spbr/) { o=k; sub(/BM_SpbrRepeat100/, "BM_OpaquePass", o);
        if (o in t) printf "ratio SPBR/opaque %s: %.2f\n", k, t[k]/t[o] } }'
  echo "== the real L_R = 100 pass beside its ceiling on the same draws, ${LUCENT_BENCH_SIZE:-1920x1080}"
  build/bench/render_cpu/lucent_render_ceiling_bench
  # RENDER_FILES: clouds to run it on too (e.g. the 100M building: lucent generate building
  # --points 100000000 --normals), natural density at 1920x1080 and at the CPU viewer's 1280x720.
  for f in ${RENDER_FILES:-}; do
    LUCENT_BENCH_DENSITY=natural LUCENT_BENCH_REPS=3 build/bench/render_cpu/lucent_render_ceiling_bench "$f"
    LUCENT_BENCH_DENSITY=natural LUCENT_BENCH_REPS=3 LUCENT_BENCH_SIZE=1280x720 build/bench/render_cpu/lucent_render_ceiling_bench "$f"
  done
fi

if [[ $what == python || $what == all ]] && [ -d build/python/lucent ]; then
  echo "== Python vs CLI render (same image)"
  scan=${PYTHON_BENCH_SCAN:-../shared/data/potree_lion_takanawa/lion_takanawa.las}
  if [ -f "$scan" ]; then
    PYTHONPATH=build/python /usr/bin/python3 bench/python/render_vs_cli.py "$lucent" "$scan" 5
  else
    echo "skipped: $scan absent (set PYTHON_BENCH_SCAN)"
  fi
fi

if [[ $what == analysis || $what == all ]]; then
  echo "== orientation pass (lucent planes, --up auto) next to the normal pass it reuses; median of 3"
  build/bench/analysis/lucent_analysis_bench --benchmark_repetitions=3 \
    --benchmark_report_aggregates_only=true 2>/dev/null |
    awk '/_median/ {print; split($1, f, "/"); t[f[1] "/" f[2]]=$2} END {
      for (k in t) if (k ~ /BM_Orientations/) { n=k; sub(/BM_Orientations/, "BM_NormalPass", n);
        if (n in t) printf "orientations / normal pass %s: %.1f%%\n", k, 100*t[k]/t[n] } }'
fi

if [[ $what == viewer || $what == all ]]; then
  echo "== viewer back ends, ${LUCENT_BENCH_SIZE:-1280x720}, L_R = 100; median of 3"
  if [ -x build/bench/render_gpu/lucent_render_gpu_bench ]; then
    build/bench/render_gpu/lucent_render_gpu_bench --benchmark_repetitions=3 \
      --benchmark_report_aggregates_only=true 2>/dev/null | awk '/_median/ {
        ms = $2; if ($3 == "s") ms *= 1000; if ($3 == "us") ms /= 1000;
        printf "%-48s %9.1f ms  %6.1f frames/s  %s\n", $1, ms, 1000 / ms, $NF }'
  else
    echo "(viewer not built: no GL development packages)"
  fi
fi

if [[ $what == mpi || $what == all ]]; then
  echo "== mpirun lucent render: strong scaling (the plain binary beside it)"
  bash bench/mpi_scaling.sh "$lucent"
fi

if [[ $what == viewer-window || $what == all ]]; then
  if command -v xvfb-run > /dev/null && [ -x build/apps/lucent/lucent ]; then
    tmp=${TMPDIR:-/tmp}/lucent-bench; mkdir -p "$tmp"
    for n in ${E2E_POINTS:-10000000}; do
      ply=$tmp/building-$n.ply
      [ -f "$ply" ] || $lucent generate building --points "$n" --normals -o "$ply" --quiet
      echo "== viewer window, $n points, 1280x720"
      # The GL path with opacity control is left out: on llvmpipe it takes minutes at 10M.
      for run in "cpu --natural-density" "cpu" "gpu --natural-density"; do
        read -r backend density <<< "$run"
        xvfb-run -a -s "-screen 0 1400x900x24" $lucent view "$ply" --size 1280x720 --backend $backend $density \
          --auto-frames 3 --auto-screenshot "$tmp/window.png" --output-dir "$tmp" -q --auto-actions timing |
          grep '^timing' | sed "s/^/${density:---opacity 0.25} /"
      done
    done
  else
    echo "(viewer-window needs xvfb-run and the viewer)"
  fi
fi

if [[ $what == out-of-core ]]; then
  tmp=${TMPDIR:-/tmp}/lucent-bench; mkdir -p "$tmp"
  n=${OOC_POINTS:-100000000} budget=${OOC_MEMORY:-2G}
  ply=$tmp/building-$n.ply
  timed() {  # label, command...: prints seconds and peak RSS; leaves the log in $tmp/log
    local label=$1; shift
    /usr/bin/time -f "%e %M" -o "$tmp/time" "$@" > /dev/null 2> "$tmp/log" || { cat "$tmp/log"; return 1; }
    read -r secs kb < "$tmp/time"
    echo "$secs" > "$tmp/secs-$label"
    printf "%-34s %8.2f s  peak RSS %7.0f MiB\n" "$label" "$secs" "$((kb / 1024))"
  }
  echo "== $n points, building scene with normals; 1920x1080, L_R = 100, opacity 0.25"
  [ -f "$ply" ] || timed generate $lucent generate building --points "$n" --normals -o "$ply" --quiet
  for run in $(seq "${OOC_RUNS:-3}"); do
    timed in-core $lucent render "$ply" -o "$tmp/in.pfm" --size 1920x1080 --repeat 100
    timed out-of-core $lucent render "$ply" -o "$tmp/out.pfm" --size 1920x1080 --repeat 100 --memory "$budget"
    grep -o "out of core: .*" "$tmp/log" | tr '\r' '\n' | grep -v "%" | sed 's/^/    /'
    cmp -s "$tmp/in.pfm" "$tmp/out.pfm" && echo "    images identical" || echo "    IMAGES DIFFER"
    awk -v a="$(cat "$tmp/secs-out-of-core")" -v b="$(cat "$tmp/secs-in-core")" 'BEGIN { printf "    out of core / in core: %.2f\n", a / b }'
  done
fi

if [[ $what == out-of-core-1b ]]; then
  n=${OOC1B_POINTS:-1000000000} budget=${OOC1B_MEMORY:-20G}
  dir=${OOC1B_DIR:-${TMPDIR:-/tmp}/lucent-bench-1b}; mkdir -p "$dir"
  bare=$dir/building-$n.ply normals=$dir/building-$n-normals.ply
  trap 'rm -f "$bare" "$normals" "$dir/out.png"' EXIT
  # On disk at once: the bare input (16 B/pt) and the normals file (28 B/pt); then the
  # normals file and the render's temporary file (28 B per drawn point, at most one per point).
  need=$(( n * 56 + (1 << 30) )) free=$(df --output=avail -B1 "$dir" | tail -1)
  echo "== $n points, --memory $budget, in $dir: needs about $((need >> 30)) GiB of disk, $((free >> 30)) GiB free; load $(cut -d' ' -f1-3 /proc/loadavg)"
  (( free >= need )) || { echo "skipped: not enough free disk"; exit 0; }
  stage() {  # label, command...: wall, peak RSS and the out-of-core notes of one stage
    local label=$1; shift
    nice -n 10 /usr/bin/time -v -o "$dir/time" "$@" > "$dir/out" 2> "$dir/log" || { tail -5 "$dir/log"; return 1; }
    awk -v l="$label" -v n="$n" '/Elapsed \(wall clock\)/ { w = $NF } /Maximum resident/ { kb = $NF }
      END { split(w, t, ":"); s = (length(t) == 3) ? t[1]*3600 + t[2]*60 + t[3] : t[1]*60 + t[2];
            printf "%-28s %9.1f s  peak RSS %8.0f MiB  %5.1f B/point\n", l, s, kb/1024, kb*1024/n }' "$dir/time"
    cat "$dir/out" "$dir/log" | tr '\r' '\n' | grep -E "out of core|memory:|time:" | grep -v "%" | sed 's/^/    /' || true
  }
  stage "generate (no normals)" $lucent generate building --points "$n" -o "$bare" --quiet
  echo "    $(du -h "$bare" | cut -f1) on disk; load $(cut -d' ' -f1-3 /proc/loadavg)"
  stage "normals --memory $budget" $lucent normals "$bare" -o "$normals" --memory "$budget"
  rm -f "$bare"
  echo "    $(du -h "$normals" | cut -f1) on disk; input deleted; load $(cut -d' ' -f1-3 /proc/loadavg)"
  stage "render --memory $budget" $lucent render "$normals" -o "$dir/out.png" --size 1920x1080 --repeat 100 \
    --memory "$budget" --temp "$dir"
  rm -f "$normals"
  echo "    normals file deleted; load $(cut -d' ' -f1-3 /proc/loadavg)"
fi

if [[ $what == render-e2e || $what == all ]]; then
  tmp=${TMPDIR:-/tmp}/lucent-bench; mkdir -p "$tmp"
  for n in ${E2E_POINTS:-10000000}; do
    ply=$tmp/building-$n.ply
    measure() {  # label, command...
      local label=$1; shift
      /usr/bin/time -f "%e %M" -o "$tmp/time" "$@" > /dev/null 2> "$tmp/log" || { cat "$tmp/log"; return 1; }
      read -r secs kb < "$tmp/time"
      awk -v l="$label" -v s="$secs" -v kb="$kb" -v n="$n" \
        'BEGIN { printf "%-38s %8.2f s  peak %7.0f MiB  %5.1f B/point\n", l, s, kb/1024, kb*1024/n }'
    }
    echo "== $n points, building scene"
    [ -f "$ply" ] || measure "generate --normals" $lucent generate building --points "$n" --normals -o "$ply" --quiet
    measure "render natural density" $lucent render "$ply" -o "$tmp/natural.png" --size 1920x1080 --repeat 100 --natural-density -q
    measure "render --opacity 0.25 (default)" $lucent render "$ply" -o "$tmp/opacity.png" --size 1920x1080 --repeat 100 -q
    echo "-- stage by stage (wall and process CPU seconds), opacity 0.25"
    build/bench/pipelines/lucent_prepare_stages_bench "$ply"
  done
  echo "-- the preparation's steps in memory (default radius, density grid, whole density estimate, splat buffer)"
  LUCENT_BENCH_POINTS=${E2E_POINTS:-10000000} build/bench/spbr/lucent_prepare_bench --benchmark_repetitions=3 \
    --benchmark_report_aggregates_only=true 2>&1 | grep -E "median|^Run|Load"
fi

if [[ $what == laz || $what == all ]]; then
  echo "== LAZ decode: Lucent beside npm laz-perf, raw records in memory"
  bash bench/laz_vs_lazperf.sh
fi
