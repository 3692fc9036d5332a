#!/usr/bin/env bash
# mpirun -np P lucent normals where the ranks split one file between them (each counts
# and samples its own records, estimates its slabs, writes its records' part of the
# output): the same bytes for P = 1, 2, 3 as the binary run plainly, in core and out of
# core, with and without --radius, with --curvature, from PLY, LAS and a PLY with
# non-finite points; slabs that do not fit a rank's --memory run out of core there.
# Arguments: lucent, a scratch folder, whether the build has MPI (ON/OFF). Under CI=true
# a build without MPI fails here rather than skipping.
set -euo pipefail
lucent=$1 dir=$2 built=$3
fail() { echo "FAIL: $*" >&2; exit 1; }
# shellcheck source=mpi_env.sh
source "$(dirname "$0")/mpi_env.sh"

# 60k points: above 4096 records a rank for P = 3 and above the default radius's sample.
"$lucent" generate building -o bare.ply --points 60000 --seed 7 --quiet
"$lucent" convert bare.ply -o bare.las -q
# A LAS whose colours are 8-bit values but for one record in the last rank's records
# (P = 2, 3): the file is 16-bit, which only that rank's scan of its records sees.
/usr/bin/python3 - bare.las colour.las <<'PY' || fail "colour.las"
import struct, sys
data = bytearray(open(sys.argv[1], "rb").read())
start, = struct.unpack_from("<I", data, 96)
form, length = data[104] & 0x3F, struct.unpack_from("<H", data, 105)[0]
count, = struct.unpack_from("<I", data, 107)
rgb = {2: 20, 3: 28, 5: 28, 7: 30, 8: 30, 10: 30}[form]
for i in range(count):
    at = start + i * length + rgb
    values = struct.unpack_from("<3H", data, at)
    struct.pack_into("<3H", data, at, *[v >> 8 for v in values])
struct.pack_into("<3H", data, start + (count * 9 // 10) * length + rgb, 65535, 0, 0)
open(sys.argv[2], "wb").write(data)
PY
cp bare.ply nan.ply
body=$(( $(grep -abo 'end_header' nan.ply | head -1 | cut -d: -f1) + 11 ))
stride=$(( ($(stat -c %s nan.ply) - body) / 60000 ))
for i in 3 20000 20001 41000 59999; do  # x of these records: NaN
  printf '\x00\x00\xc0\x7f' | dd of=nan.ply bs=1 seek=$((body + stride * i)) conv=notrunc status=none
done

# name, input, options: the plain binary in core, then P = 1, 2, 3.
check() {
  local name=$1 input=$2; shift 2
  "$lucent" normals "$input" -o "$name.ply" -q "$@" > "$name.txt"
  for p in 1 2 3; do
    on $p normals "$input" -o "$name-$p.ply" "$@" > "$name-$p.txt" 2> "$name-$p.log" || fail "$name, P = $p: exit $?"
    cmp "$name.ply" "$name-$p.ply" || fail "$name: the normals of P = $p differ from one process"
    [ "$(sed -n 2p "$name.txt")" = "$(sed -n 2p "$name-$p.txt")" ] ||
      fail "$name, P = $p counts other zero normals or drops: $(sed -n 2p "$name-$p.txt")"
    grep -q "on $p ranks\?" "$name-$p.txt" || fail "$name: the summary does not say $p ranks: $(cat "$name-$p.txt")"
    [ "$(wc -l < "$name-$p.txt")" -eq 3 ] || fail "$name, P = $p: not one summary: $(cat "$name-$p.txt")"
    if [ $p -gt 1 ]; then
      grep -q "out of core on $p ranks: each counted and sampled about" "$name-$p.log" ||
        fail "$name, P = $p: the records were not split: $(cat "$name-$p.log")"
      grep -q "passes over the input by each rank" "$name-$p.txt" || fail "$name, P = $p: not streamed on ranks"
    fi
  done
}
check default bare.ply
check radius bare.ply --radius 0.6 --curvature
check fromlas bare.las --curvature
check colour colour.las
check finite nan.ply
# Text: each rank's first pass counts the rows (and settles the columns), then every pass
# reads the rank's own rows; a CSV with a header and a PTS of two count blocks.
"$lucent" convert bare.ply -o ascii.ply --ascii -q
{ echo "x,y,z,r,g,b,part"; sed '1,/^end_header/d' ascii.ply | tr ' ' ','; } > bare.csv
sed '1,/^end_header/d' ascii.ply | awk 'NR == 1 { print 25000 } NR == 25001 { print 35000 } { print $1, $2, $3, $7, $4, $5, $6 }' > bare.pts
check csv bare.csv
check pts bare.pts --radius 0.6
grep -q "dropped 5 points" finite-3.txt || fail "nan.ply: not 5 points dropped: $(cat finite-3.txt)"
# Each rank's slabs out of core within its --memory (per rank: 16 bytes a point of its
# records, 32 MiB fixed, 6 MiB for the normals in flight, the rest for a slab at 72 bytes a
# point; at P = 2 about 7900 points): more slabs than the 4 a rank planned otherwise, the same bytes.
"$lucent" normals bare.ply -o small.ply --curvature -q > /dev/null
for p in 2 3; do
  on $p normals bare.ply -o small-$p.ply --curvature --memory 39M > small-$p.txt 2> small-$p.log || fail "small, P = $p: exit $?"
  cmp small.ply small-$p.ply || fail "small: the normals of P = $p in out-of-core slabs differ from one process"
  slabs=$(sed -n 's/.*out of core: \([0-9]*\) slabs.*/\1/p' small-$p.txt)
  [ $p -eq 3 ] || [ "${slabs:-0}" -gt $((4 * p)) ] || fail "small, P = $p: not more slabs than 4 a rank: $(cat small-$p.txt)"
done
# Ranks that were given different options are refused, nothing written.
status=0
timeout 120 "${mpi[@]}" -np 1 "$lucent" normals bare.ply -o mixed.ply : -np 1 "$lucent" normals bare.ply --radius 0.2 -o mixed.ply \
  > /dev/null 2> mixed.log || status=$?
[ $status -ne 0 ] && [ $status -ne 124 ] || fail "mixed options exited $status"
grep -q '^lucent: the ranks read different clouds or chose different radii' mixed.log || fail "mixed options: $(cat mixed.log)"
[ -e mixed.ply ] && fail "an output was written from mixed ranks"
ls .*.tmp* > /dev/null 2>&1 && fail "a temporary file was left behind"
echo "mpi normals end to end: ok"
