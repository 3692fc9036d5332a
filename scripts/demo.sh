#!/usr/bin/env bash
# The demo: builds Lucent, generates the two-storey building scene (2M points, seeded),
# and renders it transparently to out/demo.png (and a white-background, wall-highlight
# variant to out/demo-walls.png).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh > /dev/null
mkdir -p out
lucent=build/apps/lucent/lucent
[ -f out/building.ply ] || "$lucent" generate building -o out/building.ply --normals --seed 1
"$lucent" render out/building.ply -o out/demo.png --size 1280x960 --light top --light-space world
"$lucent" render out/building.ply -o out/demo-walls.png --size 1280x960 --bg white --light front-left
echo "wrote out/demo.png and out/demo-walls.png"
