#!/usr/bin/env bash
# The viewer end to end: `lucent view --headless` writes an image, and the window opens
# under Xvfb, converges and saves a screenshot (--auto-frames). Exit 77 = skipped (no
# Xvfb, no GL), except under CI=true where that is a failure.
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
command -v xvfb-run >/dev/null || skip "xvfb-run not installed"
for backend in cpu gpu; do
  xvfb-run -a -s "-screen 0 800x600x24" "$lucent" view "$work/plane.ply" --size 320x240 --repeat 16 \
    --backend "$backend" --auto-frames 3 --auto-screenshot "$work/window-$backend.png" --output-dir "$work" -q
  [ -s "$work/window-$backend.png" ] || { echo "no screenshot from the $backend back end"; exit 1; }
done
echo "ok"
