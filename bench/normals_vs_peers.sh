#!/usr/bin/env bash
# Normals on the same file and thread count: Lucent against Open3D 0.16 (python3-open3d)
# and PCL 1.13 (NormalEstimationOMP, bench/peers/pcl_normals.cpp). Peers are installed
# when missing (apt-get) and built here, never by Lucent's own build.
#
#   bench/normals_vs_peers.sh [POINTS] [THREADS] [RUNS]     (defaults 1000000 2 3)
#   PEER_RUNS=1 bench/normals_vs_peers.sh 10000000           (peers take minutes per run)
#   PEERS="open3d knn 16" ...   only the peer modes named (comma-separated); PEERS=none: Lucent only
#
# Input: a scanned-building-like cloud from build/bench/index/lucent_make_scan_cloud,
# cached in $LUCENT_BENCH_DIR (default build/bench-data), with the radius R that gives
# ~20 neighbours. Times are medians over RUNS: Lucent's are the whole process (read,
# index, normals and writing the output); the peers' are measured in process (read,
# k-d tree, normals; no output, no interpreter start-up). Peak RSS is per process.
# Accuracy (mean angle to the true normals, sign ignored, tree crowns excluded) is
# printed for inputs of up to 20M points.
set -euo pipefail
cd "$(dirname "$0")/.."
POINTS=${1:-1000000}
THREADS=${2:-2}
RUNS=${3:-3}
PEER_RUNS=${PEER_RUNS:-$RUNS}
WORK=${LUCENT_BENCH_DIR:-build/bench-data}
PY=/usr/bin/python3   # Debian's python, where python3-open3d lives
mkdir -p "$WORK" build/peers

# Lucent and the generator.
if [ ! -f build/build.ninja ] && [ ! -f build/Makefile ]; then cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release; fi
cmake --build build --target lucent lucent_make_scan_cloud > /dev/null
LUCENT=build/apps/lucent/lucent

# Peers.
missing=()
for p in python3-open3d libpcl-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "installing peers: ${missing[*]}"
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" > /dev/null
fi
PCL=build/peers/pcl_normals
if [ ! -x "$PCL" ] || [ bench/peers/pcl_normals.cpp -nt "$PCL" ]; then
  echo "building $PCL"
  # shellcheck disable=SC2046
  g++ -O3 -DNDEBUG -fopenmp -std=c++17 bench/peers/pcl_normals.cpp -o "$PCL" \
    $(pkg-config --cflags --libs pcl_io pcl_features pcl_search pcl_kdtree pcl_common) -w
fi

# Input.
IN="$WORK/scan_$POINTS.ply"
TRUTH=""
((POINTS <= 20000000)) && TRUTH="$WORK/scan_${POINTS}_truth.ply"
if [ ! -f "$IN" ] || [ ! -f "$IN.radius" ] || { [ -n "$TRUTH" ] && [ ! -f "$TRUTH" ]; }; then
  echo "generating $IN"
  build/bench/index/lucent_make_scan_cloud "$POINTS" "$IN" ${TRUTH:+--truth "$TRUTH"} > "$IN.radius"
fi
R=$(cat "$IN.radius")
OUT="$WORK/lucent_out_$POINTS.ply"
echo "input: $IN ($POINTS points, R = $R), $THREADS threads, median of $RUNS runs (peers $PEER_RUNS), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"

median() { sort -g | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }

declare -A SECONDS_OF RSS_OF ERROR_OF
ORDER=()
# run NAME KIND COMMAND...: KIND "lucent" times the process, "peer" reads the in-process
# seconds from the second field the peer prints.
run() {
  local name=$1 kind=$2; shift 2
  local times=() rss=() line runs=$RUNS
  [ "$kind" = peer ] && runs=$PEER_RUNS
  for ((i = 0; i < runs; ++i)); do
    line=$( { /usr/bin/time -f "TIME %e %M" "$@" > "$WORK/run.out"; } 2>&1 | grep '^TIME' || true)
    [ -n "$line" ] || { echo "$name failed"; return; }
    rss+=("$(echo "$line" | cut -d' ' -f3)")
    if [ "$kind" = lucent ]; then times+=("$(echo "$line" | cut -d' ' -f2)")
    else times+=("$(cut -d' ' -f2 "$WORK/run.out")"); fi
  done
  SECONDS_OF[$name]=$(printf '%s\n' "${times[@]}" | median)
  RSS_OF[$name]=$(printf '%s\n' "${rss[@]}" | median)
  if [ "$kind" = peer ] && [ "$(wc -w < "$WORK/run.out")" -ge 4 ]; then ERROR_OF[$name]=$(cut -d' ' -f4 "$WORK/run.out"); fi
  ORDER+=("$name")
  printf '  %-28s %8.2f s\n' "$name" "${SECONDS_OF[$name]}"
}

run "lucent radius R" lucent "$LUCENT" normals "$IN" -o "$OUT" --radius "$R" --threads "$THREADS" --quiet
[ -n "$TRUTH" ] && ERROR_OF["lucent radius R"]=$($PY bench/peers/open3d_normals.py error "$OUT" "$TRUTH" | cut -d' ' -f2)
run "lucent default radius" lucent "$LUCENT" normals "$IN" -o "$OUT" --threads "$THREADS" --quiet
[ -n "$TRUTH" ] && ERROR_OF["lucent default radius"]=$($PY bench/peers/open3d_normals.py error "$OUT" "$TRUTH" | cut -d' ' -f2)
run "lucent hybrid(R, 30)" lucent "$LUCENT" normals "$IN" -o "$OUT" --radius "$R" --max-nn 30 --threads "$THREADS" --quiet
[ -n "$TRUTH" ] && ERROR_OF["lucent hybrid(R, 30)"]=$($PY bench/peers/open3d_normals.py error "$OUT" "$TRUTH" | cut -d' ' -f2)
run "lucent knn 16" lucent "$LUCENT" normals "$IN" -o "$OUT" --knn 16 --threads "$THREADS" --quiet
[ -n "$TRUTH" ] && ERROR_OF["lucent knn 16"]=$($PY bench/peers/open3d_normals.py error "$OUT" "$TRUTH" | cut -d' ' -f2)
rm -f "$OUT"
PEERS=${PEERS:-all}
wanted() { [ "$PEERS" = all ] || [[ ",$PEERS," == *",$1,"* ]]; }
export OMP_NUM_THREADS=$THREADS
wanted "open3d knn 16" && run "open3d knn 16" peer $PY bench/peers/open3d_normals.py estimate "$IN" knn 16 $TRUTH
wanted "open3d hybrid(R, 30)" && run "open3d hybrid(R, 30)" peer $PY bench/peers/open3d_normals.py estimate "$IN" hybrid "$R" 30 $TRUTH
wanted "pcl knn 16" && run "pcl knn 16" peer "$PCL" "$IN" knn 16 "$THREADS"
wanted "pcl radius R" && run "pcl radius R" peer "$PCL" "$IN" radius "$R" "$THREADS"
unset OMP_NUM_THREADS

fastest=""
for name in "${ORDER[@]}"; do
  [[ $name == lucent* ]] && continue
  if [ -z "$fastest" ] || awk "BEGIN {exit !(${SECONDS_OF[$name]} < ${SECONDS_OF[$fastest]})}"; then fastest=$name; fi
done
echo
printf '%-24s %9s %12s %10s %12s %12s\n' tool seconds points/s "RSS B/pt" "vs fastest" "mean error"
for name in "${ORDER[@]}"; do
  awk -v n="$name" -v s="${SECONDS_OF[$name]}" -v r="${RSS_OF[$name]}" -v f="${SECONDS_OF[${fastest:-$name}]}" \
      -v p="$POINTS" -v e="${ERROR_OF[$name]:--}" 'BEGIN {
        printf "%-24s %9.2f %12.0f %10.1f %11.2fx %11s\n", n, s, p / s, r * 1024 / p, f / s, (e == "-" ? "-" : e "°")
      }'
done
echo "fastest peer: ${fastest:-none run}; 'vs fastest' = its seconds / this tool's seconds; load now $(cut -d' ' -f1-3 /proc/loadavg)"
