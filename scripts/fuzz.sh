#!/usr/bin/env bash
# Builds the reader fuzzers with clang (build-fuzz/) and runs each for SECONDS (default
# 20) from a seed corpus: small generated files plus the shared scans when present.
# Exit status is non-zero if any fuzzer finds a crash; its reproducer is left in
# build-fuzz/crashes/. Usage: scripts/fuzz.sh [SECONDS] [reader...]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-20}"
shift || true
readers=("$@")
((${#readers[@]})) || readers=(ply las laz pcd pts ptx xyz spbr e57 photo)
command -v clang++ >/dev/null || { echo "fuzz.sh: clang++ is needed (apt-get install clang libclang-rt-dev)"; exit 1; }

CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLUCENT_BUILD_FUZZERS=ON \
  -DLUCENT_BUILD_TESTS=OFF -DLUCENT_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-fuzz --target "${readers[@]/#/fuzz_}"

data="${LUCENT_SHARED_DATA_DIR:-$(pwd)/../shared/data}"
mkdir -p build-fuzz/crashes
status=0
for r in "${readers[@]}"; do
  corpus="build-fuzz/corpus/$r"
  mkdir -p "$corpus"
  # Seeds: the shared files of this format under 1 MB (copied into the build folder, never the repo).
  case "$r" in
    xyz) pattern='*.xyz' ;; photo) pattern='*.png' ;; *) pattern="*.$r" ;;
  esac
  # LAZ inputs at most 64 KB, on one OpenMP thread: a decoder builds ~0.5 MB of models
  # per thread and every point is decoded under ASan, so a 600 KB seed (110k points)
  # took ~1 s a run, its mutants as long, and a second thread only spun beside the first:
  # 34 runs in CI's 10 s. Small files reach the same code.
  max_kb=1024 threads=()
  [ "$r" = laz ] && max_kb=64 threads=(OMP_NUM_THREADS=1)
  if [ -d "$data" ]; then
    find "$data" -name "$pattern" -size -"${max_kb}"k -exec cp -n {} "$corpus/" \; 2>/dev/null || true
  fi
  case "$r" in
    ply) cp fuzz/corpus/*.ply "$corpus/" ;;
    laz) cp fuzz/corpus/*.laz "$corpus/" ;;
    pts) printf '2\n1 2 3 4 5 6 7\n1.5 2.5 3.5 -4 0 0 255\n' > "$corpus/seed.pts" ;;
    ptx) printf '1\n2\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 0 0 0\n0 1 0 0\n0 0 1 0\n10 20 30 1\n1 2 3 0.5\n0 0 0 0.5\n' > "$corpus/seed.ptx" ;;
    xyz) printf 'x,y,z,r,g,b\n1,2,3,4,5,6\n7,8,9,10,11,12\n' > "$corpus/seed.xyz" ;;
    spbr) printf '#/SPBR_ASCII_Data\n#/RepeatLevel 10\n#/NumParticles 2\n#/EndHeader\n1 2 3 0 0 1 255 0 0\n4 5 6 1 0 0 0 255 0\n' > "$corpus/seed.spbr" ;;
    photo)  # a PNG and, where ffmpeg is installed, a JPEG of it (the shared previews above are large)
      printf '\x89PNG\r\n\x1a\n\0\0\0\rIHDR\0\0\0\x01\0\0\0\x01\x08\x02\0\0\0\x90wS\xde\0\0\0\x0cIDATx\x9cc\xf8\xcf\xc0\0\0\x03\x01\x01\0\xc9\xfe\x92\xef\0\0\0\0IEND\xaeB`\x82' > "$corpus/seed.png"
      if command -v ffmpeg > /dev/null; then
        ffmpeg -loglevel error -y -f lavfi -i testsrc=size=32x24 -frames:v 1 "$corpus/seed.jpg" || true
      fi ;;
    pcd) printf 'VERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F U\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n1 2 3 255\n4 5 6 65280\n' > "$corpus/seed.pcd" ;;
  esac
  dict=()
  [ -f "fuzz/$r.dict" ] && dict=(-dict="fuzz/$r.dict")
  echo "== fuzz_$r: ${seconds}s, $(ls "$corpus" | wc -l) seeds"
  if ! env "${threads[@]}" ASAN_OPTIONS=allocator_may_return_null=0:detect_leaks=1 build-fuzz/fuzz/fuzz_$r "$corpus" "${dict[@]}" -max_total_time="$seconds" \
      -rss_limit_mb=2048 -malloc_limit_mb=1024 -timeout=10 -max_len=$((max_kb * 1024)) -print_final_stats=1 \
      -artifact_prefix=build-fuzz/crashes/"$r"- 2>build-fuzz/fuzz_$r.log; then
    echo "fuzz_$r FAILED: see build-fuzz/fuzz_$r.log and build-fuzz/crashes/"; tail -30 build-fuzz/fuzz_$r.log; status=1
  else
    grep -E "stat::number_of_executed_units|stat::peak_rss_mb" build-fuzz/fuzz_$r.log | tr '\n' ' '; echo
  fi
done
exit $status
