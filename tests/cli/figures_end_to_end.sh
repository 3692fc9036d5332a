#!/usr/bin/env bash
# Report figures as a user makes them: a plan at 1:200 and 150 dpi with a scale bar and a
# world file, an elevation square to the walls, and the one-line errors of a scale asked
# of a perspective view.
set -euo pipefail
lucent=$1 dir=$2
rm -rf "$dir" && mkdir -p "$dir" && cd "$dir"
fail() { echo "FAIL: $*" >&2; exit 1; }

"$lucent" generate building -o building.ply --points 40000 --normals --quiet
"$lucent" render building.ply -o plan.png --size 160x120 --repeat 8 --ortho --view-from top --scale 1:200 --dpi 150 \
  --scale-bar --world-file -q
grep -aq "1:200 at 150 dpi; 0.0338667 m per pixel" plan.png || fail "PNG lacks the scale text"
grep -aq -- "--view-from top --ortho --scale 1:200 --dpi 150 --scale-bar" plan.png || fail "PNG lacks the figure options"
grep -aq "pHYs" plan.png || fail "PNG lacks pHYs"
[ "$(wc -l < plan.pgw)" -eq 6 ] || fail "world file: $(cat plan.pgw)"
# The same command without the bar: the bar's pixels are the only difference.
"$lucent" render building.ply -o plain.png --size 160x120 --repeat 8 --ortho --view-from top --scale 1:200 --dpi 150 -q
cmp -s plan.png plain.png && fail "the scale bar drew nothing"
# An elevation square to the building's walls is a valid view, and names itself.
"$lucent" render building.ply -o front.png --size 160x120 --repeat 8 --ortho --view-from front --m-per-px 0.05 -q
grep -aq -- "--view-from front --ortho --m-per-px 0.05" front.png || fail "PNG lacks the elevation's options"

if "$lucent" render building.ply -o x.png --scale 1:100 -q 2> err.txt; then fail "a scale without --ortho accepted"; fi
grep -q "^lucent: --scale: a map scale needs an orthographic view (ortho)$" err.txt || fail "scale: $(cat err.txt)"
if "$lucent" render building.ply -o x.png --ortho --view-from front --world-file -q 2> err.txt; then
  fail "a world file of an elevation accepted"
fi
grep -q "^lucent: --world-file: needs a plan" err.txt || fail "world file: $(cat err.txt)"
[ ! -e x.png ] || fail "an image was written despite the error"
if "$lucent" render building.ply -o x.png --ortho --scale 1:100 --ortho-height 3 -q 2> err.txt; then fail "two scales accepted"; fi
grep -q "give one of ortho_height, scale and metres_per_pixel" err.txt || fail "two scales: $(cat err.txt)"
echo "figures end to end: ok"
