#!/usr/bin/env bash
# LAZ decode speed, Lucent beside npm laz-perf 0.0.7 (Node, WASM) on the same files, both
# decoding the whole file into raw point records in memory, start-up timed apart; then
# Lucent's scaling over 1 and 2 threads, its read into columns (what render pays; for
# format 7 also with render's columns only, the other layers skipped), and its encode
# speed. Medians of RUNS (default 3); the load average is printed before and after, and
# "cpu" beside each wall time (the process's CPU seconds), since on a shared machine the
# wall times of 2 threads depend on what else runs. BASELINE=path/to/an/older/
# lucent_laz_vs_lazperf_bench prints its figures beside (before/after in one run).
# Not part of CI.
#
# Files (made once under build/bench-data, ~1 GB with their LAS sources):
#   autzen10m.laz  format 3, >= 10M points: the 110,000-point Autzen scan
#                  (../shared/data/pdal_autzen/autzen_trim.las) tiled side by side with
#                  shifted x and GPS time, written as LAZ by Lucent (compressor 2)
#   building7.laz  format 7: `lucent generate building` (POINTS, default 10M) as LAS 1.4
#                  format 7 (GPS time per scan line, 1-3 returns), written by Lucent
#                  (compressor 3, layered)
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${RUNS:-3}
points=${POINTS:-10000000}
data=build/bench-data
mkdir -p "$data"
[ -x build/bench/io/lucent_laz_vs_lazperf_bench ] || cmake --build build --target lucent_laz_vs_lazperf_bench lucent > /dev/null
lucent=build/apps/lucent/lucent
lazperf=build/tests/lazperf/install
bash tests/lazperf/install.sh "$lazperf" > /dev/null  # copies decode.js; installs laz-perf once

autzen=../shared/data/pdal_autzen/autzen_trim.las
if [ ! -f "$data/autzen10m.laz" ]; then
  [ -f "$autzen" ] || { echo "$autzen is absent: cannot make the format-3 file"; exit 1; }
  /usr/bin/python3 - "$autzen" "$data/autzen10m.las" "$points" <<'EOF'
import sys, numpy as np
src, dst, want = sys.argv[1], sys.argv[2], int(sys.argv[3])
b = open(src, 'rb').read()
off = int.from_bytes(b[96:100], 'little'); n = int.from_bytes(b[107:111], 'little'); L = 34
rec = np.frombuffer(b[off:off + n * L], dtype=np.uint8).reshape(n, L)
copies = -(-want // n)
x = rec[:, 0:4].copy().view('<i4').ravel(); t = rec[:, 20:28].copy().view('<f8').ravel()
span = int(x.max() - x.min()) + 100; tspan = float(t.max() - t.min()) + 1.0
header = bytearray(b[:227]); header[96:100] = (227).to_bytes(4, 'little'); header[100:104] = (0).to_bytes(4, 'little')
header[107:111] = (copies * n).to_bytes(4, 'little')
with open(dst, 'wb') as f:
    f.write(header)
    for k in range(copies):
        r = rec.copy()
        r[:, 0:4] = (x + k * span).astype('<i4').view(np.uint8).reshape(n, 4)
        r[:, 20:28] = (t + k * tspan).astype('<f8').view(np.uint8).reshape(n, 8)
        f.write(r.tobytes())
EOF
  "$lucent" convert -q "$data/autzen10m.las" -o "$data/autzen10m.laz"
fi
if [ ! -f "$data/building7.laz" ]; then
  "$lucent" generate building -q --points "$points" -o "$data/building.ply"
  "$lucent" convert -q "$data/building.ply" -o "$data/building.las"
  /usr/bin/python3 - "$data/building.las" "$data/building7.las" <<'EOF'
import sys, numpy as np
src, dst = sys.argv[1], sys.argv[2]
b = open(src, 'rb').read()
fmt = b[104] & 0x3F; off = int.from_bytes(b[96:100], 'little'); L = int.from_bytes(b[105:107], 'little')
n = int.from_bytes(b[107:111], 'little')
rec = np.frombuffer(b[off:off + n * L], dtype=np.uint8).reshape(n, L)
rgb = {2: 20, 3: 28}[fmt]
out = np.zeros((n, 36), dtype=np.uint8)
out[:, 0:14] = rec[:, 0:14]                           # x, y, z, intensity
i = np.arange(n)
returns = 1 + (i // 7) % 3; ret = 1 + i % returns   # 1-3 returns per pulse
out[:, 14] = (ret | (returns << 4)).astype(np.uint8)
out[:, 16] = rec[:, 15] & 0x1F                        # classification
out[:, 22:30] = (1e5 + (i - (ret - 1)) * 1e-5).astype('<f8').view(np.uint8).reshape(n, 8)  # one time per pulse
out[:, 30:36] = rec[:, rgb:rgb + 6]
h = bytearray(375); h[0:227] = b[0:227]
h[24:26] = bytes([1, 4]); h[94:96] = (375).to_bytes(2, 'little'); h[96:100] = (375).to_bytes(4, 'little')
h[100:104] = (0).to_bytes(4, 'little'); h[104] = 7; h[105:107] = (36).to_bytes(2, 'little')
h[107:111] = (0).to_bytes(4, 'little'); h[247:255] = n.to_bytes(8, 'little')
with open(dst, 'wb') as f:
    f.write(h); f.write(out.tobytes())
EOF
  "$lucent" convert -q "$data/building7.las" -o "$data/building7.laz"
  rm -f "$data/building.ply" "$data/building.las"
fi

echo "machine: $(nproc) cores; runs: $runs (medians); $(date -u +%FT%TZ); load average $(cut -d' ' -f1-3 /proc/loadavg)"
median() { tr ',' '\n' | sort -g | awk '{v[NR]=$1} END {print (NR % 2) ? v[(NR+1)/2] : (v[NR/2] + v[NR/2+1]) / 2}'; }
lucent_bench=build/bench/io/lucent_laz_vs_lazperf_bench
for file in autzen10m building7; do
  laz="$data/$file.laz"
  echo "== $file.laz ($(du -mL "$laz" | cut -f1) MB)"
  json=$(node "$lazperf/decode.js" "$laz" --bench "$runs")
  n=$(echo "$json" | sed 's/.*"points":\([0-9]*\).*/\1/')
  lp=$(echo "$json" | sed 's/.*"decode_s":\[\([^]]*\)\].*/\1/' | median)
  lpcpu=$(echo "$json" | sed 's/.*"cpu_s":\[\([^]]*\)\].*/\1/' | median)
  lpstart=$(echo "$json" | sed 's/.*"startup_s":\([0-9.]*\).*/\1/')
  lpopen=$(echo "$json" | sed 's/.*"open_s":\([0-9.]*\).*/\1/')
  printf "laz-perf decode (1 thread, WASM in node %s): start-up %.3f s + open %.3f s, decode median %.3f s = %.2f M points/s, cpu %.3f s\n" \
    "$(node --version)" "$lpstart" "$lpopen" "$lp" "$(echo "$n $lp" | awk '{print $1 / $2 / 1e6}')" "$lpcpu"
  for bin in ${BASELINE:+"$BASELINE"} "$lucent_bench"; do
    label=$([ "$bin" = "$lucent_bench" ] && echo "lucent" || echo "baseline")
    for t in 1 2; do
      line=$("$bin" "$laz" --threads "$t" --runs "$runs" --cloud)
      echo "$line" | sed "s/^lucent/$label/"
      s=$(echo "$line" | head -1 | sed 's/.*median of [0-9]* \([0-9.]*\) s.*/\1/')
      c=$(echo "$line" | head -1 | sed 's/.*cpu \([0-9.]*\) s.*/\1/')
      cloud=$(echo "$line" | tail -1 | sed 's/.*median of [0-9]* \([0-9.]*\) s.*/\1/')
      echo "  ratio $label ($t thread$([ "$t" = 2 ] && echo s)) / laz-perf: wall $(echo "$lp $s" | awk '{printf "%.2f", $1 / $2}'), per CPU second $(echo "$lpcpu $c" | awk '{printf "%.2f", $1 / $2}')"
      if [ "$t" = 1 ]; then one=$s; onecloud=$cloud; fi
      if [ "$t" = 2 ]; then
        echo "  $label scaling 1 -> 2 threads: decode $(echo "$one $s" | awk '{printf "%.2f", $1 / $2}'), read into columns $(echo "$onecloud $cloud" | awk '{printf "%.2f", $1 / $2}')"
      fi
    done
    if [ "$file" = building7 ]; then
      line=$("$bin" "$laz" --threads 1 --runs "$runs" --skip-layers --cloud)
      echo "$line" | sed "s/^lucent/$label/"
      s=$(echo "$line" | head -1 | sed 's/.*median of [0-9]* \([0-9.]*\) s.*/\1/')
      echo "  ratio $label (1 thread, render's layers only) / laz-perf: $(echo "$lp $s" | awk '{printf "%.2f", $1 / $2}')"
    fi
    for t in 1 2; do "$bin" "$laz" --threads "$t" --runs "$runs" --encode | tail -1 | sed "s/^lucent/$label/"; done
  done
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg); $(date -u +%FT%TZ)"
