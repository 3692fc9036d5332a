#!/usr/bin/env bash
# Out of core as a user meets it: a render with a tiny --memory (many density tiles and
# subset groups, read from a temporary file of the drawn points, or from memory where
# they fit) gives the in-core image byte for byte (PFM and PNG, text included), for
# PLY, LAS, LAZ, CSV and PTS, at the default opacity, at natural density and with a given
# point size, coloured by class, intensity or height, over a photo, clipped, printed in
# tiles, and from several inputs; normals out of core write the in-core file byte for
# byte; a job that cannot fit fails before any work with one line; refusals name what is
# not supported.
# Usage: SCRIPT LUCENT DIR
set -euo pipefail
lucent=$1 dir=$2
rm -rf "$dir" && mkdir -p "$dir" && cd "$dir"
fail() { echo "FAIL: $*" >&2; exit 1; }

"$lucent" generate building -o building.ply --points 300000 --normals --quiet
"$lucent" convert building.ply -o building.las -q
"$lucent" convert building.las -o building.laz -q
view="--size 160x120 --repeat 16 --threads 2"

for input in building.ply building.las building.laz; do
  "$lucent" render "$input" -o in.pfm $view -q
  "$lucent" render "$input" -o out.pfm $view --out-of-core --memory 40M 2> log.txt
  grep -q "out of core" log.txt || fail "$input: no out-of-core note: $(cat log.txt)"
  grep -Eq "density in [2-9][0-9]* tiles" log.txt || fail "$input: expected several density tiles: $(cat log.txt)"
  grep -Eq "[2-9][0-9]* groups of subsets" log.txt || fail "$input: expected several subset groups: $(cat log.txt)"
  grep -q "kept in a temporary file" log.txt || fail "$input: expected the drawn points in a temporary file: $(cat log.txt)"
  cmp -s in.pfm out.pfm || fail "$input: the out-of-core image differs from the in-core one"
done
# The temporary file has no name: nothing is left beside the output, or in --temp DIR.
ls | grep -q spill && fail "a temporary file was left: $(ls)"
mkdir -p scratch
"$lucent" render building.ply -o out.pfm $view --out-of-core --memory 40M --temp scratch 2> log.txt
grep -q "kept in a temporary file in scratch" log.txt || fail "--temp: not used: $(cat log.txt)"
[ -z "$(ls -A scratch)" ] || fail "--temp: a file was left: $(ls -A scratch)"
"$lucent" render building.ply -o in.pfm $view -q
cmp -s in.pfm out.pfm || fail "--temp: the out-of-core image differs"
# Points that fit in memory once drawn are kept there: one group, no file.
"$lucent" render building.ply -o out.pfm $view --out-of-core --memory 50M 2> log.txt
grep -q "kept in memory" log.txt || fail "expected the drawn points in memory: $(cat log.txt)"
cmp -s in.pfm out.pfm || fail "drawn points in memory: the out-of-core image differs"

# The PNG, its text (the equivalent command) included, is the same file.
"$lucent" render building.ply -o in.png $view -q
"$lucent" render building.ply -o out.png $view --out-of-core --memory 40M -q
cmp -s in.png out.png || fail "the out-of-core PNG differs from the in-core one"

# Natural density, a given point size, no shading, a named light.
for extra in "--natural-density" "--point-size 2 --opacity 0.4" "--no-shading --up 0,0,1" "--light top"; do
  "$lucent" render building.ply -o in.pfm $view $extra -q
  "$lucent" render building.ply -o out.pfm $view $extra --out-of-core --memory 40M -q
  cmp -s in.pfm out.pfm || fail "with $extra the out-of-core image differs"
done

# Colour by class: each block coloured as it is read. The building's `part` column renamed
# classification (its walls, floors and roof then have classes 1-6).
hdr=$(grep -abo end_header building.ply | head -1 | cut -d: -f1); hdr=$((hdr + 11))
{ head -c $hdr building.ply | sed 's/^property uchar part$/property uchar classification/'; tail -c +$((hdr + 1)) building.ply; } > classes.ply
"$lucent" render classes.ply -o in.pfm $view --color class -q
"$lucent" render classes.ply -o out.pfm $view --color class --out-of-core --memory 40M -q
cmp -s in.pfm out.pfm || fail "with --color class the out-of-core image differs"
"$lucent" render classes.ply -o grey.pfm $view --color uniform -q
cmp -s in.pfm grey.pfm && fail "--color class drew the uniform grey"

# Text scans are read in blocks too, after a first pass that settles their columns and
# colour depth: a CSV with a header line (x y z, colour, normals, an attribute) and a PTS
# whose colour starts in its second count block, rendered and given normals out of core.
"$lucent" convert building.ply -o ascii.ply --ascii -q
{ echo "x,y,z,r,g,b,nx,ny,nz,part"; sed '1,/^end_header/d' ascii.ply | tr ' ' ','; } > building.csv
rows=$(($(wc -l < building.csv) - 1)) half=$((rows / 2))
sed '1,/^end_header/d' ascii.ply | awk -v half=$half -v rows=$rows '
  NR == 1 { print half } NR <= half { print $1, $2, $3 }
  NR == half + 1 { print rows - half } NR > half { print $1, $2, $3, $10, $4, $5, $6 }' > building.pts
"$lucent" render building.csv -o in.pfm $view -q
"$lucent" render building.csv -o out.pfm $view --out-of-core --memory 40M 2> log.txt
grep -q "out of core" log.txt || fail "csv: no out-of-core note: $(cat log.txt)"
cmp -s in.pfm out.pfm || fail "csv: the out-of-core image differs from the in-core one"
"$lucent" render building.pts -o in.pfm $view --no-shading --up 0,0,1 -q
"$lucent" render building.pts -o out.pfm $view --no-shading --up 0,0,1 --out-of-core --memory 40M -q
cmp -s in.pfm out.pfm || fail "pts: the out-of-core image differs from the in-core one"
"$lucent" normals building.pts -o in_normals.ply -q
"$lucent" normals building.pts -o out_normals.ply --out-of-core --memory 40M -q
cmp -s in_normals.ply out_normals.ply || fail "pts: the out-of-core normals differ from the in-core ones"

# Colour ramps: the intensity and height stretched between the percentiles the in-core
# render finds (the same sample by id, a pass before the blocks are coloured as read).
# The `part` column renamed intensity; a copy whose rgb columns are renamed has none,
# so intensity is its default colour.
sed_ply() { { head -c $hdr building.ply | sed "$1"; tail -c +$((hdr + 1)) building.ply; } > "$2"; }
sed_ply 's/^property uchar part$/property uchar intensity/' intensity.ply
sed_ply 's/^property uchar part$/property uchar intensity/; s/^property uchar \(red\|green\|blue\)$/property uchar \10/' grey_intensity.ply
for args in "building.ply --color height" "building.ply --color height --up 0,1,0 --no-shading" \
            "intensity.ply --color intensity" "grey_intensity.ply" "building.las --color height"; do
  set -- $args
  "$lucent" render "$@" -o in.pfm $view -q 2> /dev/null
  "$lucent" render "$@" -o out.pfm $view --out-of-core --memory 40M 2> log.txt
  cmp -s in.pfm out.pfm || fail "$args: the out-of-core image differs from the in-core one: $(cat log.txt)"
  cmp -s grey.pfm out.pfm && fail "$args: drew the uniform grey"
done
"$lucent" render grey_intensity.ply -o in.pfm $view --color intensity -q
"$lucent" render grey_intensity.ply -o out.pfm $view --out-of-core --memory 40M -q
cmp -s in.pfm out.pfm || fail "grey_intensity.ply: not coloured by intensity by default"
if "$lucent" render building.ply -o none.pfm $view --color intensity --out-of-core --memory 40M 2> err.txt; then
  fail "--color intensity without the column should fail"; fi
grep -q "no intensity column to colour by" err.txt || fail "unclear intensity error: $(cat err.txt)"
# A photo behind the model (cover, and dimmed and fitted inside) only changes the resolve:
# its weights summed with the colours, group by group.
"$lucent" render building.ply -o photo.png --size 90x200 --repeat 4 -q
for fit in "--bg-fit cover" "--bg-fit contain --bg-dim 0.4"; do
  "$lucent" render building.ply -o in.pfm $view --bg-image photo.png $fit -q
  "$lucent" render building.ply -o out.pfm $view --bg-image photo.png $fit --out-of-core --memory 40M -q
  cmp -s in.pfm out.pfm || fail "--bg-image $fit: the out-of-core image differs from the in-core one"
done
"$lucent" render building.ply -o plain.pfm $view -q
cmp -s plain.pfm out.pfm && fail "--bg-image: no photo drawn"

# Clips: the passes see the kept points only, numbered as the in-core render's clipped
# cloud (its samples, percentiles and density), drawn by their ids in the whole file.
for extra in "--clip-box 2,-1,-1,12,13,6" "--clip-slab z:0:3 --color height" "--section 1,0.2,0:9 --clip-invert" \
             "--clip-box 2,-1,-1,12,13,6 --natural-density --bg-image photo.png"; do
  for input in building.ply building.laz; do
    "$lucent" render $input -o in.pfm $view $extra -q
    "$lucent" render $input -o out.pfm $view $extra --out-of-core --memory 40M 2> log.txt
    cmp -s in.pfm out.pfm || fail "$input $extra: the out-of-core image differs from the in-core one: $(cat log.txt)"
    grep -Eq "^lucent: clip: kept [0-9]+ of 300000 points" log.txt || fail "$extra: no clip note: $(cat log.txt)"
  done
done
cmp -s plain.pfm out.pfm && fail "the clip drew the whole building"
if "$lucent" render building.ply -o none.pfm $view --clip-box 50,50,50,60,60,60 --out-of-core --memory 40M 2> err.txt; then
  fail "a clip that keeps nothing should fail"; fi
grep -q "^lucent: --clip-box: keeps none of the cloud's 300000 points" err.txt || fail "unclear clip error: $(cat err.txt)"

# Prints in tiles: every group drawn in each tile's window (groups read again from the
# temporary file per tile, or one group kept in memory), the in-core print's PNG byte for
# byte; over a photo fitted per tile, clipped with a scale bar, and points sized on the
# preview (a print wider than 1024 px).
for args in "40M --size 300x200 --tile-size 64" "48M --size 1500x1000 --tile-size 256 --bg-image photo.png" \
            "64M --size 1400x900 --tile-size 256 --color height --clip-box 2,-1,-1,12,13,6 --ortho --scale-bar" \
            "64M --size 2000x1200 --tile-size 300 --opacity 0.3"; do
  set -- $args
  memory=$1; shift
  "$lucent" render building.ply -o in.png --repeat 16 --threads 2 "$@" -q
  "$lucent" render building.ply -o out.png --repeat 16 --threads 2 "$@" --out-of-core --memory $memory 2> log.txt
  cmp -s in.png out.png || fail "print $args: the out-of-core PNG differs from the in-core one: $(cat log.txt)"
  grep -q "print .* in tiles of" log.txt || fail "print $args: not printed in tiles: $(cat log.txt)"
done

# Several inputs, one scene: ids continue from file to file, each point placed at the
# first input's origin (building.las has another origin than cube.las); their columns
# must match, else refused naming the input.
"$lucent" generate cube --points 100000 --normals -o cube.ply -q
"$lucent" convert cube.ply -o cube.las -q
"$lucent" generate building --points 120000 --seed 2 --normals -o other.ply -q
for args in "building.ply other.ply" "building.las cube.las" "cube.las building.las --color height" \
            "building.las cube.las --clip-box 1,1,-1,30,30,30"; do
  "$lucent" render $args -o in.pfm $view -q
  "$lucent" render $args -o out.pfm $view --out-of-core --memory 44M 2> log.txt
  cmp -s in.pfm out.pfm || fail "$args: the out-of-core image differs from the in-core one: $(cat log.txt)"
done
grep -Eq "[2-9][0-9]* groups of subsets" log.txt || fail "several inputs: expected several subset groups: $(cat log.txt)"
if "$lucent" render building.ply cube.las -o none.pfm $view --out-of-core --memory 44M 2> err.txt; then
  fail "inputs with other columns should be refused"; fi
grep -q "cube.las: out of core, several inputs need the same columns" err.txt || fail "unclear columns error: $(cat err.txt)"

# The memory estimate picks out of core by itself when the budget is below it.
"$lucent" render building.ply -o auto.pfm $view --memory 45M 2> log.txt
grep -q "memory: 300000 points, in core about" log.txt || fail "no memory note: $(cat log.txt)"
"$lucent" render building.ply -o in.pfm $view -q
cmp -s in.pfm auto.pfm || fail "the render that chose out of core differs"

# Cannot fit: one line before any work, nothing written.
if "$lucent" render building.ply -o none.png $view --memory 2M 2> err.txt; then fail "2M should not fit"; fi
[ "$(wc -l < err.txt)" -eq 1 ] || fail "expected one error line: $(cat err.txt)"
grep -q "need at least" err.txt || fail "unclear error: $(cat err.txt)"
[ ! -e none.png ] || fail "an output was written"
# A subset too large for the budget (opacity 0.9 draws most points in every subset):
# the error says how much would do, and that much does.
if "$lucent" render building.ply -o none.pfm --size 320x240 --opacity 0.9 --out-of-core --memory 40M 2> err.txt; then
  fail "one subset should not fit 40M"; fi
need=$(sed -n 's/.*give more memory (at least \([0-9]*\) MiB).*/\1/p' err.txt)
[ -n "$need" ] || fail "no amount to give: $(cat err.txt)"
"$lucent" render building.ply -o need.pfm --size 320x240 --opacity 0.9 --out-of-core --memory ${need}M -q ||
  fail "--memory ${need}M, as the error asked, failed"
"$lucent" render building.ply -o need_in.pfm --size 320x240 --opacity 0.9 -q
cmp -s need.pfm need_in.pfm || fail "--memory ${need}M: the image differs from the in-core one"
# Out of scope: said so.
if "$lucent" render building.ply -o none.png $view --out-of-core --memory 40M --edges 2> err.txt; then
  fail "edges out of core should be refused"; fi
grep -q "no --edges" err.txt || fail "unclear refusal: $(cat err.txt)"
if "$lucent" render building.ply -o none.png $view --memory 1X 2> err.txt; then fail "1X is not a size"; fi
grep -q "is not a size" err.txt || fail "unclear size error: $(cat err.txt)"
# Normals out of core: the output file of the in-core estimate, byte for byte, for the
# default radius, a given radius with curvature and LAS and LAZ inputs; from a cloud with
# none (bare) and over normals already there (building.laz).
"$lucent" generate building -o bare.ply --points 300000 --quiet
"$lucent" convert bare.ply -o bare.las -q
# Written as PLY, and as LAS and LAZ (a streamed LAS writer, the header's bounds and
# per-return counts those of the whole cloud).
for args in "bare.ply" "bare.ply --radius 0.08 --curvature" "bare.las" "bare.las .las" "bare.ply --curvature .laz" \
            "building.laz .laz"; do
  set -- $args
  ext=.ply; [[ ${!#} == .la? ]] && ext=${!#} && set -- "${@:1:$#-1}"
  "$lucent" normals "$@" -o in_normals$ext -q > /dev/null
  "$lucent" normals "$@" -o out_normals$ext --out-of-core --memory 42M > summary.txt
  grep -Eq "out of core: [2-9][0-9]* slabs" summary.txt || fail "normals $args: expected several slabs: $(cat summary.txt)"
  cmp -s in_normals$ext out_normals$ext || fail "normals $args: the out-of-core output differs from the in-core one"
done
# A render that needs normals the file lacks gets them out of core first, into a
# temporary file it removes: the in-core render's image (which estimates the same
# normals in memory), for PLY and LAS (whose temporary file keeps its origin).
for input in bare.ply bare.las; do
  mkdir -p render_dir && rm -f render_dir/*
  "$lucent" render "$input" -o render_dir/in.pfm $view -q 2> /dev/null
  "$lucent" render "$input" -o render_dir/out.pfm $view --out-of-core --memory 40M 2> log.txt
  grep -q "estimated them out of core" log.txt || fail "$input: no note of the normals estimated first: $(cat log.txt)"
  cmp -s render_dir/in.pfm render_dir/out.pfm || fail "$input: rendered without normals out of core, the image differs"
  [ "$(ls -A render_dir)" = "$(printf 'in.pfm\nout.pfm')" ] || fail "$input: a temporary file was left: $(ls -A render_dir)"
done
# The same for a print in tiles.
"$lucent" render bare.ply -o render_dir/in.png --size 300x200 --tile-size 64 --repeat 16 --threads 2 -q 2> /dev/null
"$lucent" render bare.ply -o render_dir/out.png --size 300x200 --tile-size 64 --repeat 16 --threads 2 --out-of-core --memory 40M -q 2> /dev/null
cmp -s render_dir/in.png render_dir/out.png || fail "bare.ply: printed in tiles without normals out of core, the PNG differs"
if "$lucent" normals bare.ply -o knn.ply --knn 12 --out-of-core --memory 42M 2> err.txt; then fail "--knn out of core should be refused"; fi
grep -q "not --knn" err.txt || fail "unclear refusal: $(cat err.txt)"
[ ! -e knn.ply ] || fail "a refused job wrote its output"
# Planes out of core: the same report, from the surface sample drawn in passes.
"$lucent" planes building.las --json -q > in_planes.json
"$lucent" planes building.las --json -q --out-of-core --memory 40M > out_planes.json
cmp -s in_planes.json out_planes.json || fail "planes out of core differ: $(diff in_planes.json out_planes.json | head -5)"
# A file that cannot fit on the disk is refused before any work.
if "$lucent" generate building --points 100000000000 -o huge.ply 2> err.txt; then fail "a 1.6 TB generate should be refused"; fi
grep -q "GB free" err.txt || fail "unclear disk error: $(cat err.txt)"
[ ! -e huge.ply ] || fail "a refused generate left a file"
echo "out of core end to end: ok"
