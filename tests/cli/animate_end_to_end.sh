#!/usr/bin/env bash
# lucent animate as a user runs it: a light sweep and an orbit to numbered PNG frames,
# each frame byte for byte the file `lucent render` writes from the command line stored
# in it (so s, the light and the camera are all in that line), and an MP4 whose frame
# count, size and rate ffprobe reads back, within 40 dB PSNR of the PNG frames.
set -euo pipefail
lucent=$1 dir=$2
rm -rf "$dir" && mkdir -p "$dir" && cd "$dir"
fail() { echo "FAIL: $*" >&2; exit 1; }
# The tEXt value of KEY in a PNG (tEXt chunks are plain: key NUL value).
png_text() {
  python3 - "$1" "$2" <<'PY'
import struct, sys
data = open(sys.argv[1], 'rb').read()
pos = 8
while pos < len(data):
    n, kind = struct.unpack('>I4s', data[pos:pos + 8])
    body = data[pos + 8:pos + 8 + n]
    if kind == b'tEXt':
        key, _, value = body.partition(b'\0')
        if key.decode('latin-1') == sys.argv[2]:
            print(value.decode('latin-1'))
            break
    pos += 12 + n
PY
}

"$lucent" generate building -o building.ply --points 30000 --normals --quiet
common=(--size 97x64 --repeat 12 --frames 4)

"$lucent" animate building.ply -o sweep_%02d.png --light-sweep 0:360 "${common[@]}" -q
for k in 00 01 02 03; do [ -f sweep_$k.png ] || fail "no frame sweep_$k.png"; done
[ ! -e sweep_04.png ] || fail "a whole turn of 4 frames wrote a fifth"
cmp -s sweep_00.png sweep_01.png && fail "the light sweep did not change the image"
for k in 00 02; do
  line=$(png_text sweep_$k.png lucent:command)
  [[ $line == "lucent render "*"--cross-section "* ]] || fail "frame $k: no --cross-section in '$line'"
  # shellcheck disable=SC2086
  "$lucent" render building.ply ${line#lucent render } -o check.png -q
  cmp -s check.png sweep_$k.png || fail "sweep frame $k differs from its own command: $line"
done

"$lucent" animate building.ply -o orbit_%d.png --orbit 90 "${common[@]}" --light-space world --light 1,1,2 -q
line=$(png_text orbit_3.png lucent:command)
# shellcheck disable=SC2086
"$lucent" render building.ply ${line#lucent render } -o check.png -q
cmp -s check.png orbit_3.png || fail "orbit frame 3 differs from its own command: $line"
cmp -s orbit_0.png orbit_3.png && fail "the orbit did not move the camera"

# Errors a user can make, each one line.
if "$lucent" animate building.ply -o frames.png --orbit 90 -q 2> err.txt; then fail "a pattern without %d accepted"; fi
grep -q "^lucent: frames.png: numbered frames need a %d or %0Nd field" err.txt || fail "pattern: $(cat err.txt)"
if "$lucent" animate building.ply -o v.mp4 -q 2> err.txt; then fail "no path accepted"; fi
grep -q "give --light-sweep AZ0:AZ1 or --orbit DEG" err.txt || fail "no path: $(cat err.txt)"
if "$lucent" animate building.ply -o v.mp4 --light-sweep 0-90 -q 2> err.txt; then fail "bad sweep accepted"; fi
grep -q "^lucent: --light-sweep: expected AZ0:AZ1 in degrees" err.txt || fail "sweep: $(cat err.txt)"

if command -v ffmpeg > /dev/null && command -v ffprobe > /dev/null; then
  # A denser scene, as videos are: on a sparse one 4:2:0 chroma alone costs the 40 dB.
  "$lucent" generate building -o dense.ply --points 200000 --normals --quiet
  video=(--size 161x120 --repeat 32 --frames 4 --light-sweep 0:360)
  "$lucent" animate dense.ply -o dense_%02d.png "${video[@]}" -q
  "$lucent" animate dense.ply -o sweep.mp4 "${video[@]}" --fps 12 -q
  probe=$(ffprobe -v error -select_streams v:0 -count_frames \
    -show_entries stream=codec_name,width,height,r_frame_rate,nb_read_frames -of csv=p=0 sweep.mp4)
  [ "$probe" = "h264,162,120,12/1,4" ] || fail "ffprobe says '$probe' (expected h264, 161 padded to 162 x 120, 12 fps, 4 frames)"
  psnr=$(ffmpeg -hide_banner -nostdin -i sweep.mp4 -framerate 12 -i dense_%02d.png \
    -lavfi "[0:v]format=rgb24,crop=161:120:0:0[a];[1:v]format=rgb24[b];[a][b]psnr" -f null - 2>&1 |
    sed -n 's/.*PSNR.* average:\([0-9.inf]*\).*/\1/p')
  awk -v p="$psnr" 'BEGIN { exit !(p == "inf" || p + 0 >= 40) }' || fail "video PSNR $psnr dB < 40 against the PNG frames"
  ls .*.tmp* > /dev/null 2>&1 && fail "a temporary file was left behind"
  echo "video: $probe, PSNR $psnr dB"
elif [ "${CI:-}" = true ]; then
  fail "ffmpeg is not installed (scripts/install-deps.sh installs it)"
else
  echo "skipped the video part: ffmpeg is not installed"
fi
echo "animate end to end: ok"
