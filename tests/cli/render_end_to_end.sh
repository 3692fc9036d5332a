#!/usr/bin/env bash
# generate -> render as a user would: PNG and PFM written, parameters in the PNG, the
# same image for 1 and 2 threads, inputs never overwritten, unshaded when asked.
set -euo pipefail
lucent=$1 dir=$2
rm -rf "$dir" && mkdir -p "$dir" && cd "$dir"
fail() { echo "FAIL: $*" >&2; exit 1; }

"$lucent" generate cube -o cube.ply --points 60000 --normals --quiet
"$lucent" render cube.ply -o a.png --size 160x120 --repeat 16 --threads 1 -q
"$lucent" render cube.ply -o b.png --size 160x120 --repeat 16 --threads 2 -q
cmp -s a.png b.png || fail "1 and 2 threads gave different images"
grep -aq "lucent render --size 160x120 --repeat 16" a.png || fail "PNG lacks the equivalent command"

"$lucent" render cube.ply -o a.pfm --size 160x120 --repeat 16 -q
[ "$(head -c 3 a.pfm | od -An -c | tr -d ' ')" = 'PF\n' ] || fail "PFM magic"
size=$(stat -c %s a.pfm)
header=$(head -c 20 a.pfm | head -n 3 | wc -c)
[ "$size" -eq $((header + 160 * 120 * 12)) ] || fail "PFM size $size"

before=$(md5sum cube.ply)
if "$lucent" render cube.ply -o cube.ply 2> err.txt; then fail "wrote over the input"; fi
[ "$(md5sum cube.ply)" = "$before" ] || fail "input changed"

# Without normals and with --no-shading the render still succeeds; with normals missing
# Lucent estimates them and says so.
"$lucent" generate plane -o plane.ply --points 20000 --quiet
"$lucent" render plane.ply -o plane.png --size 64x64 --repeat 4 2> log.txt
grep -q "estimated them by PCA" log.txt || fail "no note about estimated normals"
"$lucent" render plane.ply -o plane2.png --size 64x64 --repeat 4 --no-shading -q
# An SPBR file's header sets the defaults; the command line overrides them.
printf '#/SPBR_ASCII_Data\n#/RepeatLevel 4\n#/ImageResolution 48\n#/BGColorRGBByte 255 255 255\n#/LambertShading 0.5 0.5\n#/NumParticles 3\n#/EndHeader\n0 0 0 0 0 1 255 0 0\n1 0 0 0 0 1 0 255 0\n0 1 0 0 0 1 0 0 255\n' > tri.spbr
"$lucent" render tri.spbr -o tri.png -q
grep -aq "lucent render --size 48x48 --repeat 4 --bg 1,1,1 --kd 0.5 --ka 0.5" tri.png || fail "SPBR directives not applied"
"$lucent" render tri.spbr -o tri2.png --size 32x16 --kd 0.9 -q
grep -aq "lucent render --size 32x16 --repeat 4 --bg 1,1,1 --kd 0.9 --ka 0.5" tri2.png || fail "options do not override SPBR"
# Opacity per input and per class (the generated scenes' part): the equivalent command
# keeps them, and an attribute the inputs lack is named with the ones they have.
"$lucent" generate building -o building.ply --points 40000 --normals --quiet
"$lucent" render building.ply cube.ply -o two.png --size 64x48 --repeat 8 --opacity 0.1,0.8 -q
grep -aq -- "--opacity 0.1,0.8 " two.png || fail "PNG lacks the per-input opacities"
"$lucent" render building.ply -o parts.png --size 64x48 --repeat 8 --opacity-by part=5:0,1:0.6 -q
grep -aq -- "--opacity 0.25 --opacity-by part=1:0.6,5:0 " parts.png || fail "PNG lacks --opacity-by"
if "$lucent" render building.ply -o none.png --opacity-by class=2:0 2> err.txt; then fail "unknown attribute accepted"; fi
grep -q "^lucent: --opacity-by: no attribute 'class' in the cloud (it has: part)$" err.txt || fail "unknown attribute: $(cat err.txt)"
echo "render end to end: ok"
