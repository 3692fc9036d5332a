#!/usr/bin/env bash
# LAZ as a user meets it: convert to and from LAZ, render a .laz (the image equals that of
# the same points as .las, byte for byte, with 1 and 2 threads), normals written to LAZ,
# info naming the LASzip VLR; the shared samples when present. Usage: SCRIPT LUCENT DIR [DATA]
set -euo pipefail
lucent=$1 dir=$2 data=${3:-}
rm -rf "$dir" && mkdir -p "$dir" && cd "$dir"
fail() { echo "FAIL: $*" >&2; exit 1; }

"$lucent" generate building -o building.ply --points 120000 --quiet
"$lucent" convert building.ply -o building.las -q
"$lucent" convert building.las -o building.laz -q
"$lucent" convert building.laz -o back.las -q
cmp -s building.las back.las || fail "LAS -> LAZ -> LAS changed the file"
[ "$(stat -c %s building.laz)" -lt "$(( $(stat -c %s building.las) / 2 ))" ] || fail "LAZ is not smaller than half the LAS"
"$lucent" info building.laz -q > info.txt
grep -q "compression: LASzip compressor 2 (pointwise chunked), coder 0, version 3.4r3, options 0x00000000, chunk size 50000, items POINT10/20B/v2 RGB12/6B/v2" info.txt ||
  fail "info does not show the LASzip VLR: $(cat info.txt)"

"$lucent" render building.las -o las.pfm --size 96x72 --repeat 8 --threads 2 -q
"$lucent" render building.laz -o laz1.pfm --size 96x72 --repeat 8 --threads 1 -q
"$lucent" render building.laz -o laz2.pfm --size 96x72 --repeat 8 --threads 2 -q
cmp -s las.pfm laz1.pfm || fail "the .laz renders differently from its .las"
cmp -s laz1.pfm laz2.pfm || fail "1 and 2 threads render the .laz differently"

# Normals as extra bytes: written to LAZ and LAS, read back as normals (no estimate note).
"$lucent" normals building.ply -o normals.laz -q
"$lucent" convert normals.laz -o normals.las -q
"$lucent" render normals.laz -o n1.pfm --size 64x48 --repeat 4 2> log.txt
grep -q "estimated them" log.txt && fail "normals in the LAZ were not read: $(cat log.txt)"
"$lucent" render normals.las -o n2.pfm --size 64x48 --repeat 4 -q
cmp -s n1.pfm n2.pfm || fail "normals.laz and normals.las render differently"

# Real LAZ from other writers, against the laz-perf decoding beside it.
if [ -n "$data" ] && [ -f "$data/laz_samples/autzen_trim.laz" ]; then
  "$lucent" render "$data/laz_samples/autzen_trim.laz" -o autzen_laz.pfm --size 96x72 --repeat 8 -q
  "$lucent" render "$data/laz_samples/autzen_trim.decoded.las" -o autzen_las.pfm --size 96x72 --repeat 8 -q
  cmp -s autzen_laz.pfm autzen_las.pfm || fail "autzen_trim.laz renders differently from its decoded .las"
fi
echo "laz end to end: ok"
