#!/usr/bin/env bash
# lucent planes and the named lights as a user runs them: the JSON keys and values on
# the generated building, the up line and the resolved light printed by render, and the
# one-line errors of a name the scan cannot satisfy.
set -euo pipefail
lucent=$1 dir=$2
rm -rf "$dir" && mkdir -p "$dir" && cd "$dir"
fail() { echo "FAIL: $*" >&2; exit 1; }

"$lucent" generate building -o building.ply --points 200000 --normals --quiet
"$lucent" planes building.ply --json > planes.json
/usr/bin/python3 - planes.json <<'PY' || fail "planes --json"
import json, sys
j = json.load(open(sys.argv[1]))
assert set(j) == {"up", "up_reason", "directions"}, j.keys()
assert j["up"] == [0.0, 0.0, 1.0], j["up"]
assert isinstance(j["up_reason"], str) and j["up_reason"], j["up_reason"]
d = j["directions"]
assert len(d) == 5, len(d)
for x in d:
    assert set(x) == {"normal", "fraction", "kind", "planes"}, x.keys()
    for p in x["planes"]:
        assert set(p) == {"offset", "fraction", "extent_min", "extent_max"}, p.keys()
assert [x["kind"] for x in d] == ["horizontal", "vertical", "vertical", "oblique", "oblique"], [x["kind"] for x in d]
assert all(d[k]["fraction"] >= d[k + 1]["fraction"] for k in range(4))
floors = [round(p["offset"], 1) for p in d[0]["planes"]]
assert floors == [0.0, 2.8, 3.0, 5.5], floors
assert all(x["normal"][2] > 0 for x in d if x["kind"] != "vertical")  # signed toward +up
PY
"$lucent" planes building.ply | grep -q "^up +Z (auto: " || fail "planes: no up line"
"$lucent" planes building.ply --up 0,1,0 | grep -q "^up +Y (given with --up)" || fail "planes: --up not obeyed"

"$lucent" render building.ply -o walls.png --size 96x96 --repeat 4 --light walls-1 2> log.txt
grep -q "^lucent: up +Z (auto: " log.txt || fail "render: no up line"
grep -q "^lucent: light walls-1: " log.txt || fail "render: the light used is not printed"
grep -aq -- "--light-space world" walls.png || fail "the equivalent command lacks the resolved light"

if "$lucent" render building.ply -o x.png --size 32x32 --repeat 2 --light dir:9 2> err.txt; then fail "dir:9 accepted"; fi
grep -q "^lucent: --light: dir:9 does not exist; the scan has 5 directions (dir:0 to dir:4)" err.txt || fail "dir:9: $(cat err.txt)"
"$lucent" generate plane -o plane.ply --points 20000 --normals --quiet
if "$lucent" render plane.ply -o x.png --size 32x32 --repeat 2 --light walls 2> err.txt; then fail "walls accepted on a plane"; fi
grep -q "^lucent: --light: walls needs a wall (vertical) direction; the scan has none" err.txt || fail "walls: $(cat err.txt)"
echo "planes end to end: ok"
