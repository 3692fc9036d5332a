#!/usr/bin/env bash
# A model over its photographed surroundings and a print in tiles, as a user makes them:
# --bg-image with a PNG and a JPEG (ffmpeg makes the JPEG), the PNG's command reproducing
# the image, the one-line errors of a bad photo; a print in small tiles whose pixels (the
# PNG's IDAT bytes: same encoder, same pixels) equal the untiled render's.
set -euo pipefail
lucent=$1 dir=$2
rm -rf "$dir" && mkdir -p "$dir" && cd "$dir"
fail() { echo "FAIL: $*" >&2; exit 1; }
py=/usr/bin/python3
# The concatenated IDAT chunks of a PNG, as hex: the pixels as the encoder wrote them.
idat() { "$py" - "$1" <<'PY'
import struct, sys
d = open(sys.argv[1], 'rb').read(); p = 8; out = b''
while p < len(d):
    n, = struct.unpack('>I', d[p:p + 4]); t = d[p + 4:p + 8]
    if t == b'IDAT': out += d[p + 8:p + 8 + n]
    p += 12 + n
print(out.hex())
PY
}
# A photo: a 180x120 gradient with noise, as an 8-bit RGB PNG.
"$py" - <<'PY'
import random, struct, zlib
w, h = 180, 120
random.seed(4)
raw = b''.join(b'\0' + bytes(v for x in range(w) for v in (x * 255 // w, y * 255 // h, random.randrange(256)))
               for y in range(h))
chunk = lambda t, d: struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d))
open('photo.png', 'wb').write(b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', w, h, 8, 2, 0, 0, 0)) +
                              chunk(b'IDAT', zlib.compress(raw)) + chunk(b'IEND', b''))
PY
"$lucent" generate building -o building.ply --points 40000 --normals --quiet

"$lucent" render building.ply -o over.png --size 160x120 --repeat 8 --bg-image photo.png --bg-fit stretch --bg-dim 0.25 -q
grep -aq -- "--bg-image photo.png --bg-fit stretch --bg-dim 0.25" over.png || fail "PNG lacks the photo options"
"$lucent" render building.ply -o plain.png --size 160x120 --repeat 8 -q
[ "$(idat over.png)" != "$(idat plain.png)" ] || fail "the photo changed nothing"
# The PNG's command reproduces its pixels.
cmd=$(grep -ao "lucent render --size[^[:cntrl:]]*" over.png | head -1)
eval "\"$lucent\" render building.ply -o again.png -q ${cmd#lucent render}" 2> /dev/null
[ "$(idat over.png)" = "$(idat again.png)" ] || fail "the PNG's command renders other pixels: $cmd"

if command -v ffmpeg > /dev/null; then
  ffmpeg -loglevel error -y -i photo.png photo.jpg
  "$lucent" render building.ply -o jpeg.png --size 160x120 --repeat 8 --bg-image photo.jpg --bg-fit contain -q
  head -c $(($(wc -c < photo.jpg) / 2)) photo.jpg > cut.jpg
  if "$lucent" render building.ply -o x.png --size 64x48 --bg-image cut.jpg -q 2> err.txt; then fail "a cut JPEG accepted"; fi
  grep -q "^lucent: --bg-image: cut.jpg: bad jpeg (" err.txt || fail "cut jpeg: $(cat err.txt)"
  [ "$(wc -l < err.txt)" -eq 1 ] || fail "cut jpeg: more than one line: $(cat err.txt)"
fi
if "$lucent" render building.ply -o x.png --size 64x48 --bg-image building.ply -q 2> err.txt; then fail "a PLY accepted as a photo"; fi
grep -q "^lucent: --bg-image: building.ply: not a png or jpeg file (unknown signature)$" err.txt || fail "not a photo: $(cat err.txt)"
if "$lucent" render building.ply -o x.png --size 64x48 --bg-dim 0.5 -q 2> err.txt; then fail "--bg-dim without a photo accepted"; fi
grep -q "^lucent: --bg-dim: needs a photo (bg_image)$" err.txt || fail "bg-dim: $(cat err.txt)"
[ ! -e x.png ] || fail "an image was written despite the errors"

# A print in 32-pixel tiles (not dividing 150x100) is the untiled image, pixel for pixel.
"$lucent" render building.ply -o whole.png --size 150x100 --repeat 8 --bg-image photo.png --ortho -q
"$lucent" render building.ply -o tiled.png --size 150x100 --repeat 8 --bg-image photo.png --ortho --tile-size 32 -q
[ "$(idat whole.png)" = "$(idat tiled.png)" ] || fail "tiled print differs from the untiled image"
grep -aq -- "--tile-size 32" tiled.png || fail "PNG lacks --tile-size"
if "$lucent" render building.ply -o x.pfm --size 150x100 --tile-size 32 -q 2> err.txt; then fail "tiled PFM accepted"; fi
grep -q "^lucent: x.pfm: a print in tiles" err.txt || fail "tiled pfm: $(cat err.txt)"
# The scale bar of a plan at 1:200 crosses tiles as it lies on the whole image.
"$lucent" render building.ply -o bar.png --size 150x100 --repeat 8 --ortho --view-from top --scale 1:200 --scale-bar -q
"$lucent" render building.ply -o bar_tiled.png --size 150x100 --repeat 8 --ortho --view-from top --scale 1:200 --scale-bar \
  --tile-size 32 -q
[ "$(idat bar.png)" = "$(idat bar_tiled.png)" ] || fail "the tiled print's scale bar differs"
# A world file needs a plan: a print of another view stops before any tile is drawn.
if "$lucent" render building.ply -o wf.png --size 150x100 --ortho --tile-size 32 --world-file -q 2> err.txt; then
  fail "a world file of a perspective print accepted"
fi
grep -q "^lucent: --world-file: needs a plan" err.txt || fail "print world file: $(cat err.txt)"
[ ! -e wf.png ] || fail "a print was written despite the world file's error"
echo "photo and print end to end: ok"
