#!/usr/bin/env bash
# The viewer end to end: `lucent view --headless` writes an image, and the window opens
# under Xvfb, converges and saves a screenshot (--auto-frames). Exit 77 = skipped (no
# Xvfb, no GL), except under CI=true where that is a failure. The test actions must leave
# their trace: load-view applies a prepared view file (light, background, L_R).
set -euo pipefail
lucent="$1"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
skip() {
  if [ "${CI:-}" = "true" ]; then echo "CI=true: $1"; exit 1; fi
  echo "skipped: $1"; exit 77
}
"$lucent" generate plane --points 20000 --normals -o "$work/plane.ply" -q
"$lucent" view "$work/plane.ply" --headless -o "$work/headless.png" --size 160x120 --repeat 16 -q ||
  skip "no headless GL context"
[ -s "$work/headless.png" ] || { echo "no headless image"; exit 1; }
# The SPBR header's settings apply to view as to render (one scene loader).
printf '#/SPBR_ASCII_Data\n#/RepeatLevel 4\n#/ImageResolution 48\n#/BGColorRGBByte 255 255 255\n#/NumParticles 3\n#/EndHeader\n0 0 0 0 0 1 255 0 0\n1 0 0 0 0 1 0 255 0\n0 1 0 0 0 1 0 0 255\n' > "$work/tri.spbr"
"$lucent" view "$work/tri.spbr" --headless -o "$work/tri.png" -q
grep -aq "lucent render --size 48x48 --repeat 4 --bg 1,1,1" "$work/tri.png" || { echo "view --headless ignored the SPBR header"; exit 1; }
command -v xvfb-run >/dev/null || skip "xvfb-run not installed"
for backend in cpu gpu; do
  out="$work/$backend"
  mkdir -p "$out"
  # load-view first reads this file: its light, background and L_R differ from the command line's.
  cat > "$out/view.json" <<'EOF'
{"light": "0.6,0,0.8", "lightSpace": "view", "background": [0.25, 0.5, 0.75], "repeat": 24}
EOF
  xvfb-run -a -s "-screen 0 800x600x24" "$lucent" view "$work/plane.ply" --size 320x240 --repeat 16 \
    --backend "$backend" --auto-frames 3 --auto-screenshot "$out/window.png" --output-dir "$out" -q \
    --auto-actions load-view,pick,screenshot,sweep,save-view,load-view,copy-command,timing > "$out/log.txt"
  cat "$out/log.txt"
  for f in window.png lucent-shot-0000.png lucent-sweep-0000/frame-0003.png view.json; do
    [ -s "$out/$f" ] || { echo "$backend back end: $f missing"; exit 1; }
  done
  grep -qxF "view loaded from $out/view.json: light 0.600000,0.000000,0.800000 (view space), background 0.25,0.5,0.75, L_R = 24" \
    "$out/log.txt" || { echo "$backend: load-view did not apply the view file"; exit 1; }
  grep -q "^rebuilt: L_R = 24," "$out/log.txt" || { echo "$backend: load-view did not rebuild for its L_R"; exit 1; }
  grep -q '"lightSpace": "world"' "$out/view.json" || { echo "$backend: picking did not switch the light to world space"; exit 1; }
  grep -Eq "video: (ffmpeg -framerate|.*lucent-sweep-[0-9]+\.mp4)" "$out/log.txt" || { echo "$backend: no video or ffmpeg command"; exit 1; }
  if command -v ffmpeg > /dev/null; then ls "$out"/lucent-sweep-*.mp4 > /dev/null || { echo "$backend: no sweep video"; exit 1; }; fi
  grep -q "^lucent render .* --repeat 24 --bg 0.25,0.5,0.75 .* --eye .* -o view.png" "$out/log.txt" ||
    { echo "$backend: no equivalent command with the loaded view"; exit 1; }
  grep -Eq "^timing \($backend back end, 320x240, 20000 points, L_R = 24\): orbiting, median frame [0-9.]+ ms .* over 59 frames" \
    "$out/log.txt" || { echo "$backend: no timing line"; exit 1; }
done
# The Highlight list: one row sets the light by name (the same path as a click).
"$lucent" generate building --points 60000 --normals -o "$work/building.ply" -q
xvfb-run -a -s "-screen 0 800x600x24" "$lucent" view "$work/building.ply" --size 200x150 --repeat 4 --backend cpu \
  --auto-frames 1 --auto-screenshot "$work/hl.png" --output-dir "$work" -q \
  --auto-actions highlight:floors,highlight:walls-1,copy-command > "$work/hl.txt"
cat "$work/hl.txt"
grep -qxF "light floors: 0.0000,0.0000,1.0000 (world)" "$work/hl.txt" || { echo "highlight floors did not set the light"; exit 1; }
grep -q "^light walls-1: " "$work/hl.txt" || { echo "highlight walls-1 did not set the light"; exit 1; }
grep -q "^lucent render .* --light-space world" "$work/hl.txt" || { echo "the copied command lacks the highlight"; exit 1; }
# The Clip panel: "slab = this storey" around the look-at (the upper storey, floor at
# z = 3, eaves at 5.5), a section, edges; the copied command carries them and `lucent
# render` of it keeps the same points and draws as the viewer's rebuild.
xvfb-run -a -s "-screen 0 800x600x24" "$lucent" view "$work/building.ply" --size 200x150 --repeat 4 --backend cpu \
  --auto-frames 1 --auto-screenshot "$work/clip.png" --output-dir "$work" -q \
  --auto-actions slab-storey,section:x:12,edges,copy-command > "$work/clip.txt"
cat "$work/clip.txt"
command=$(grep -m1 "^lucent render " "$work/clip.txt")
case "$command" in
  *" --clip-slab z:2.9"*":2.49"*" --section x:12 --edges --edge-strength 4 --edge-threshold 0.04 -o view.png") ;;
  *) echo "the copied command lacks the clip or the edges: $command"; exit 1 ;;
esac
kept=$(grep "^clip: kept" "$work/clip.txt" | tail -1 | sed 's/ of .*//')
draws=$(grep "^rebuilt: " "$work/clip.txt" | tail -1 | sed 's/.* stored points, \([0-9]*\) draws/\1/')
args=${command#lucent render }
eval "\"\$lucent\" render ${args% -o view.png} -o \"\$work/again.png\"" 2> "$work/again.txt" ||
  { cat "$work/again.txt"; echo "render of the copied command failed"; exit 1; }
grep -q "^lucent: $kept of 60000 points$" "$work/again.txt" || { cat "$work/again.txt"; echo "render kept other points than the viewer ($kept)"; exit 1; }
grep -q "^lucent: [0-9]* points ($draws draws over" "$work/again.txt" || { cat "$work/again.txt"; echo "render drew other than the viewer ($draws)"; exit 1; }
# Zoom, then "copy as command": `lucent render` of the copied line gives the viewer's
# screenshot of that view (CPU back end, its own size), pixel for pixel: the command
# carries s itself, so the zoom changes the view but not the opacity.
mkdir -p "$work/zoom"
xvfb-run -a -s "-screen 0 800x600x24" "$lucent" view "$work/building.ply" --size 200x150 --repeat 8 --backend cpu \
  --auto-frames 1 --auto-screenshot "$work/zoom-window.png" --output-dir "$work/zoom" -q \
  --auto-actions zoom:3,screenshot:1,copy-command > "$work/zoom.txt" 2>&1 ||
  { cat "$work/zoom.txt"; echo "the zoom run failed"; exit 1; }
cat "$work/zoom.txt"
shot=$(ls "$work"/zoom/lucent-shot-*.png | head -1)
[ -s "$shot" ] || { echo "no screenshot after the zoom"; exit 1; }
command=$(grep -m1 "^lucent render " "$work/zoom.txt")
args=${command#lucent render }
eval "\"\$lucent\" render ${args% -o view.png} -o \"\$work/zoom-render.png\" -q" ||
  { echo "render of the copied command failed: $command"; exit 1; }
if command -v ffmpeg > /dev/null; then
  ffmpeg -loglevel error -y -i "$shot" -f rawvideo -pix_fmt rgb24 "$work/shot.rgb"
  ffmpeg -loglevel error -y -i "$work/zoom-render.png" -f rawvideo -pix_fmt rgb24 "$work/render.rgb"
  cmp -s "$work/shot.rgb" "$work/render.rgb" || { echo "render of the copied command differs from the zoomed screenshot"; exit 1; }
fi
echo "ok"
