#!/usr/bin/env bash
# The demo: installs what is missing, builds Lucent, generates the two-storey building
# scene (2M points, seeded, with its exact normals) and renders it transparently:
#   out/demo.png        floors highlighted: world light from above (the paper's Fig. 8a)
#   out/demo-walls.png  white background, view light from the front-left (Fig. 9a)
#   out/demo-walls-1.png  Step 2 by name: the wall family facing the camera lit (lucent planes)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh > /dev/null
mkdir -p out
lucent=build/apps/lucent/lucent
[ -f out/building.ply ] || "$lucent" generate building -o out/building.ply --normals --seed 1
"$lucent" render out/building.ply -o out/demo.png --size 1024x768 --opacity 0.2 --point-size 1.5 \
  --light top --light-space world
"$lucent" render out/building.ply -o out/demo-walls.png --size 1024x768 --opacity 0.2 --point-size 1.5 \
  --bg white --light front-left
"$lucent" render out/building.ply -o out/demo-walls-1.png --size 1024x768 --opacity 0.2 --light walls-1
echo "wrote out/demo.png, out/demo-walls.png and out/demo-walls-1.png"
