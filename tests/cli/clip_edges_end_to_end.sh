#!/usr/bin/env bash
# Clip boxes, slabs, sections and edges as a user gives them: repeatable options among
# the inputs, the clip and the edges in the PNG's
# equivalent command, and that command giving itself again.
set -euo pipefail
lucent=$1 dir=$2
rm -rf "$dir" && mkdir -p "$dir" && cd "$dir"
fail() { echo "FAIL: $*" >&2; exit 1; }
# The PNG's command up to its last option, --section here (the chunk's CRC follows it).
command_of() { grep -ao "lucent render [^[:cntrl:]]*" "$1" | head -1 | sed 's/^lucent render //; s/\(--section [^ ]*:24\).*/\1/'; }

"$lucent" generate building -o building.ply --points 60000 --normals --quiet
# Two boxes (their union), a storey slab and a diagonal section.
"$lucent" render --clip-box 0,0,0,10,12,9 building.ply --clip-box 15,0,0,20,6,9 --clip-slab z:-0.1:2.8 \
  --section 1,1,0:24 -o clip.png --size 120x90 --repeat 8 2> log.txt
grep -q "^lucent: clip: kept [0-9]* of 60000 points$" log.txt || fail "no clip note: $(cat log.txt)"
grep -aq -- "--clip-box 0,0,0,10,12,9 --clip-box 15,0,0,20,6,9 --clip-slab z:-0.10000000000000001:2.7999999999999998 --section 1,1,0:24" clip.png ||
  fail "PNG lacks the clip: $(command_of clip.png)"
grep -aq "lucent:clipped-points" clip.png || fail "PNG lacks the clipped point count"
# The equivalent command gives the same request again (the clip round-trips).
eval "\"$lucent\" render building.ply $(command_of clip.png | sed 's/ -o [^ ]*//') -o again.png -q"
[ "$(command_of again.png)" = "$(command_of clip.png)" ] || fail "the equivalent command is not its own: $(command_of again.png)"
# Inverted, the clip keeps the rest: the two counts add up to the cloud.
"$lucent" render building.ply --section x:8 -o a.png --size 64x48 --repeat 4 2> a.txt
"$lucent" render building.ply --section x:8 --clip-invert -o b.png --size 64x48 --repeat 4 2> b.txt
kept_a=$(sed -n 's/^lucent: clip: kept \([0-9]*\) of.*/\1/p' a.txt)
kept_b=$(sed -n 's/^lucent: clip: kept \([0-9]*\) of.*/\1/p' b.txt)
[ $((kept_a + kept_b)) -eq 60000 ] || fail "section and its inverse keep $kept_a + $kept_b points"
# A box over half the plane [-5, 5]^2 keeps half its points.
"$lucent" generate plane -o plane.ply --points 20000 --quiet
"$lucent" render plane.ply --clip-box -5,-5,-1,0,5,1 -o half.png --size 64x64 --repeat 4 --no-shading 2> half.txt
half=$(sed -n 's/^lucent: clip: kept \([0-9]*\) of.*/\1/p' half.txt)
[ "$half" -gt 9000 ] && [ "$half" -lt 11000 ] || fail "half the plane kept $half points"
# Edges: the note, the PNG's command and count.
"$lucent" generate cube -o cube.ply --points 40000 --normals --quiet
"$lucent" render cube.ply --edges --edge-color 1,0,0 -o edges.png --size 96x72 --repeat 8 2> edges.txt
grep -q "^lucent: warning: the cloud has no surface variation for --edges: estimated it" edges.txt || fail "no estimate note"
grep -q "^lucent: edges: [0-9]* of 40000 points above surface variation 0.04$" edges.txt || fail "no edge note: $(cat edges.txt)"
grep -aq -- "--edges --edge-strength 4 --edge-threshold 0.04 --edge-color 1,0,0" edges.png || fail "PNG lacks the edges"
# A file's own curvature column is used as it is (no estimate).
"$lucent" normals cube.ply -o cube_curv.ply --curvature --quiet
"$lucent" render cube_curv.ply --edges -o edges2.png --size 96x72 --repeat 8 2> edges2.txt
if grep -q "no surface variation" edges2.txt; then fail "estimated although the file has curvature"; fi
echo "figures end to end: ok"
