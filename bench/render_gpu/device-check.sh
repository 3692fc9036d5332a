#!/usr/bin/env bash
# The issue's GPU figures, for a machine with a real GPU: points/s and converged frames/s
# of the GPU path for 10M and 100M points at 1920x1080, L_R = 100 (headless EGL, device
# platform on the NVIDIA driver). Needs a build with the viewer (LUCENT_BUILD_VIEWER) in
# build/. 100M points take ~8 GB of host memory to generate and 1.6 GB on the GPU.
set -euo pipefail
cd "$(dirname "$0")/../.."
nvidia-smi --query-gpu=name,memory.total --format=csv,noheader || true
LUCENT_BENCH_SIZE=1920x1080 LUCENT_BENCH_POINTS="${POINTS:-10000000,100000000}" \
  ./build/bench/render_gpu/lucent_render_gpu_bench --benchmark_filter='Gpu' \
  --benchmark_repetitions=5 --benchmark_report_aggregates_only=true --benchmark_min_time=0.2
