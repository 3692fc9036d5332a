#!/usr/bin/env bash
# mpirun -np P lucent render|normals on this machine (loopback, --oversubscribe): the
# same bytes for P = 1, 2, 3 as the binary run plainly, one summary and one set of
# warnings (rank 0's), and a failing input ends every rank with one message, no hang.
# Arguments: lucent, a scratch folder, whether the build has MPI (ON/OFF). Under CI=true
# a build without MPI fails here rather than skipping.
set -euo pipefail
lucent=$1 dir=$2 built=$3
fail() { echo "FAIL: $*" >&2; exit 1; }
# shellcheck source=mpi_env.sh
source "$(dirname "$0")/mpi_env.sh"

"$lucent" generate building -o bare.ply --points 200000 --quiet
"$lucent" generate building -o normals.ply --points 200000 --normals --quiet
view=(--size 320x240)

# Render: PFM for P = 1, 2, 3 and PNG (its text too) against the plain run; without
# normals in the input every rank estimates them, identically.
for input in normals bare; do
  "$lucent" render $input.ply -o $input.pfm "${view[@]}" -q
  "$lucent" render $input.ply -o $input.png "${view[@]}" -q
  for p in 1 2 3; do
    on $p render $input.ply -o $input-$p.pfm "${view[@]}" 2> $input-$p.log || fail "$input, P = $p: exit $?"
    cmp $input.pfm $input-$p.pfm || fail "$input: the PFM of P = $p differs from one process"
    rank_word=ranks; [ $p -eq 1 ] && rank_word=rank
    [ "$(grep -c "^lucent: 200000 points .* on $p $rank_word " $input-$p.log)" -eq 1 ] ||
      fail "$input, P = $p: not one summary saying '$p $rank_word': $(cat $input-$p.log)"
  done
  on 2 render $input.ply -o $input-2.png "${view[@]}" -q
  cmp $input.png $input-2.png || fail "$input: the PNG of P = 2 differs from one process"
done
[ "$(grep -c 'warning: the cloud has no normals' bare-3.log)" -eq 1 ] || fail "the normals warning is not said once: $(cat bare-3.log)"
# With normals in the file the ranks stream it and hold only their draws; without, they
# first split its normals into a temporary PLY (removed after), then stream that; one rank
# holds the whole cloud as the plain program does (unless out of core), and so do ranks
# given a LAS file without normals (their PLY of its points would have another origin).
grep -q "every rank streams the input and keeps only the points drawn in its subsets" normals-2.log ||
  fail "normals.ply was not streamed on ranks: $(cat normals-2.log)"
for p in 2 3; do
  grep -q "warning: the cloud has no normals: estimated them on $p ranks" bare-$p.log &&
    grep -q "every rank streams the input" bare-$p.log || fail "bare.ply, P = $p: not normals first, then streamed: $(cat bare-$p.log)"
done
grep -q "every rank prepares the whole cloud" bare-1.log || fail "bare.ply, P = 1: not the whole-cloud path: $(cat bare-1.log)"
# A render that reads no normals (no shading, a given up) streams a file without them.
"$lucent" render bare.ply -o flat.pfm "${view[@]}" --no-shading --up 0,0,1 -q
on 2 render bare.ply -o flat-2.pfm "${view[@]}" --no-shading --up 0,0,1 2> flat-2.log || fail "flat, P = 2: exit $?"
cmp flat.pfm flat-2.pfm || fail "flat: the PFM of P = 2 differs from one process"
grep -q "every rank streams the input" flat-2.log && ! grep -q "no normals" flat-2.log ||
  fail "flat: not streamed without normals: $(cat flat-2.log)"
ls -A | grep -q "lucent-normals" && fail "a temporary normals file was left: $(ls -A | grep lucent-normals)"
"$lucent" convert bare.ply -o bare.las -q
"$lucent" render bare.las -o bare-las.pfm "${view[@]}" -q
on 2 render bare.las -o bare-las-2.pfm "${view[@]}" 2> bare-las-2.log || fail "bare.las, P = 2: exit $?"
cmp bare-las.pfm bare-las-2.pfm || fail "bare.las: the PFM of P = 2 differs from one process"
grep -q "every rank prepares the whole cloud" bare-las-2.log || fail "bare.las did not take the whole-cloud path: $(cat bare-las-2.log)"
# Ranks read their own records for the count and samples: binary PLY, LAS and LAZ, and a
# PLY with non-finite points (ids by the finite counts, samples drawn again).
"$lucent" convert normals.ply -o normals.las -q
"$lucent" convert normals.ply -o normals.laz -q
cp normals.ply nan.ply
body=$(( $(grep -abo 'end_header' nan.ply | head -1 | cut -d: -f1) + 11 ))
for i in 5 70000 70001 150000 199999; do  # x of these records: NaN (28-byte records)
  printf '\x00\x00\xc0\x7f' | dd of=nan.ply bs=1 seek=$((body + 28 * i)) conv=notrunc status=none
done
# A CSV too: every rank's first pass counts its rows, then each reads its own.
"$lucent" convert normals.ply -o ascii.ply --ascii -q
{ echo "x,y,z,r,g,b,nx,ny,nz,part"; sed '1,/^end_header/d' ascii.ply | tr ' ' ','; } > normals.csv
for input in normals.csv normals.las normals.laz nan.ply; do
  "$lucent" render $input -o one.pfm "${view[@]}" -q
  for p in 2 3; do
    on $p render $input -o split-$p.pfm "${view[@]}" 2> split-$p.log || fail "$input, P = $p: exit $?"
    cmp one.pfm split-$p.pfm || fail "$input: the PFM of P = $p differs from one process"
    grep -q "out of core on $p ranks: each counted and sampled about" split-$p.log ||
      fail "$input, P = $p: the records were not split: $(cat split-$p.log)"
    grep -Eq "density in [0-9]+ tiles \([0-9]+ passes\) shared by $p ranks" split-$p.log ||
      fail "$input, P = $p: the density's tiles were not shared: $(cat split-$p.log)"
    grep -q "kept in memory, sent by the ranks that read them" split-$p.log ||
      fail "$input, P = $p: the draws were not sent between ranks: $(cat split-$p.log)"
  done
done
grep -q "^lucent: 199995 points" split-3.log || fail "nan.ply: not 199995 finite points: $(cat split-3.log)"
# The dropped points said once, as one process says it (the sum over the ranks' records).
for p in 2 3; do
  [ "$(grep -c '^lucent: warning: dropped 5 points with NaN or infinite coordinates$' split-$p.log)" -eq 1 ] ||
    fail "nan.ply, P = $p: the dropped points are not said once: $(cat split-$p.log)"
done
# Ranks whose share does not fit their --memory (per rank) draw it in groups, from a
# temporary file of their own draws or from memory; the same bytes.
for p in 1 2 3; do
  on $p render normals.ply -o groups-$p.pfm "${view[@]}" --memory 40M 2> groups-$p.log || fail "groups, P = $p: exit $?"
  cmp normals.pfm groups-$p.pfm || fail "groups: the PFM of P = $p differs from one process"
  grep -Eq "out of core: ([2-9]|[1-9][0-9]+) groups of subsets" groups-$p.log || fail "P = $p drew its share in one group: $(cat groups-$p.log)"
done
grep -aq "rank" normals-2.png && fail "the PNG text mentions ranks"

# Normals: contiguous ranges per rank, gathered by rank 0; the same file.
"$lucent" normals bare.ply -o n.ply --curvature > n.txt
"$lucent" normals bare.ply -o k.ply --knn 12 > k.txt
for p in 2 3; do
  on $p normals bare.ply -o n-$p.ply --curvature > n-$p.txt
  cmp n.ply n-$p.ply || fail "normals of P = $p differ from one process"
  [ "$(sed -n 2p n.txt)" = "$(sed -n 2p n-$p.txt)" ] || fail "P = $p counts other zero normals: $(sed -n 2p n-$p.txt)"
  grep -q "on $p ranks" n-$p.txt || fail "the normals summary does not say $p ranks"
done
on 2 normals bare.ply -o k-2.ply --knn 12 > /dev/null
cmp k.ply k-2.ply || fail "knn normals of P = 2 differ from one process"

# Failures: every rank fails (a bad file), or one of them does (MPMD: rank 1 reads a file
# that is not there); each ends the job with one message and no output.
echo "not a cloud" > bad.ply
status=0; on 2 render bad.ply -o bad.png -q 2> bad.log || status=$?
[ $status -ne 0 ] && [ $status -ne 124 ] || fail "a bad input under mpirun exited $status"
[ "$(grep -c '^lucent: bad.ply: not a ply file' bad.log)" -eq 1 ] || fail "not one message: $(cat bad.log)"
[ -e bad.png ] && fail "an output was written"
# MPMD runs: rank 0 runs `lucent A`, the next N ranks `lucent B` (words split on spaces);
# sets status, stderr in LOG.
mpmd() {
  local log=$1 a=$2 n=$3 b=$4; status=0
  # shellcheck disable=SC2086
  timeout 120 "${mpi[@]}" -np 1 "$lucent" $a : -np "$n" "$lucent" $b > /dev/null 2> "$log" || status=$?
  [ $status -ne 0 ] && [ $status -ne 124 ] || fail "$log: exited $status"
}
mpmd one.log "render normals.ply -o one.png ${view[*]} -q" 2 "render missing.ply -o one.png ${view[*]} -q"
[ "$(grep -c '^lucent: rank 1: missing.ply: cannot open' one.log)" -eq 1 ] || fail "not one message naming rank 1: $(cat one.log)"
[ -e one.png ] && fail "an output was written although rank 1 failed"
# Ranks that read different clouds (one node's copy differs) or prepare different scenes
# would add up a meaningless image: refused.
mpmd mixed.log "render normals.ply -o mixed.png ${view[*]} -q" 1 "render bare.ply -o mixed.png ${view[*]} -q"
grep -q '^lucent: the ranks read different clouds' mixed.log || fail "mixed clouds: $(cat mixed.log)"
mpmd options.log "render normals.ply -o mixed.png ${view[*]} -q" 1 "render normals.ply -o mixed.png ${view[*]} --opacity 0.3 -q"
grep -q '^lucent: the ranks prepared different scenes' options.log || fail "mixed options: $(cat options.log)"
mpmd radii.log "normals bare.ply -o mixed.ply" 1 "normals bare.ply --radius 0.3 -o mixed.ply"
grep -q '^lucent: the ranks read different clouds or chose different radii' radii.log || fail "mixed radii: $(cat radii.log)"
[ -e mixed.png ] || [ -e mixed.ply ] && fail "an output was written from mixed ranks"
status=0; on 2 normals bad.ply -o bad-n.ply 2> badn.log || status=$?
[ $status -ne 0 ] && [ $status -ne 124 ] || fail "normals of a bad input exited $status"
grep -q '^lucent: bad.ply: not a ply file' badn.log || fail "normals: no message: $(cat badn.log)"
# Out of core without normals in the file: a PLY's normals first, split, then streamed;
# a LAS (every rank would hold the whole cloud) refused before any work.
on 2 render bare.ply -o oc.pfm "${view[@]}" --out-of-core -q || fail "bare.ply out of core on 2 ranks: exit $?"
cmp bare.pfm oc.pfm || fail "bare.ply out of core on 2 ranks: the PFM differs from one process"
status=0; on 2 render bare.las -o oc.png "${view[@]}" --out-of-core -q 2> oc.log || status=$?
[ $status -ne 0 ] && grep -q "under mpirun this job holds the whole cloud on every rank (ranks stream a job that takes normals in the file)" oc.log ||
  fail "out of core on ranks: $(cat oc.log)"
# Not split yet: a print in tiles, refused with its flag.
status=0; on 2 render normals.ply -o tiles.png "${view[@]}" --tile-size 128 -q 2> tiles.log || status=$?
[ $status -ne 0 ] && grep -q "^lucent: --tile-size: a print in tiles runs as one process" tiles.log || fail "tiles on ranks: $(cat tiles.log)"
# A photo behind the model: the ranks sum its weights with the colours; streamed
# (normals.ply) and with the whole cloud on every rank (bare.ply), the same bytes.
for input in normals bare; do
  "$lucent" render $input.ply -o photo.pfm "${view[@]}" --bg-image normals.png -q 2> /dev/null
  on 2 render $input.ply -o photo-2.pfm "${view[@]}" --bg-image normals.png -q 2> /dev/null
  cmp photo.pfm photo-2.pfm || fail "$input: the photo background of P = 2 differs from one process"
done
# A clip: the ranks hold the whole cloud (the streamed render clips in one process only),
# the same bytes; out of core on ranks it is refused before any work, saying why.
"$lucent" render normals.ply -o clip.pfm "${view[@]}" --clip-box 2,-1,-1,12,13,6 -q
on 2 render normals.ply -o clip-2.pfm "${view[@]}" --clip-box 2,-1,-1,12,13,6 -q
cmp clip.pfm clip-2.pfm || fail "a clip: the PFM of P = 2 differs from one process"
status=0; on 2 render normals.ply -o clip-oc.pfm "${view[@]}" --clip-box 2,-1,-1,12,13,6 --out-of-core -q 2> clip.log || status=$?
[ $status -ne 0 ] && grep -q "(ranks stream a job that takes no clip): run it as one process" clip.log ||
  fail "a clip out of core on ranks: $(cat clip.log)"
# Several inputs likewise: the whole cloud on every rank; refused out of core on ranks.
"$lucent" render normals.ply bare.ply -o two.pfm "${view[@]}" -q 2> /dev/null
on 2 render normals.ply bare.ply -o two-2.pfm "${view[@]}" -q 2> /dev/null
cmp two.pfm two-2.pfm || fail "two inputs: the PFM of P = 2 differs from one process"
status=0; on 2 render normals.ply normals.ply -o two-oc.pfm "${view[@]}" --out-of-core -q 2> two.log || status=$?
[ $status -ne 0 ] && grep -q "(ranks stream a job that takes one input file)" two.log || fail "two inputs out of core on ranks: $(cat two.log)"
# The colour ramps from the ranks' samples by id: height, and intensity (the default of a
# copy whose `part` column is renamed intensity and whose rgb columns are renamed away).
hdr=$(( $(grep -abo end_header normals.ply | head -1 | cut -d: -f1) + 11 ))
{ head -c $hdr normals.ply | sed 's/^property uchar part$/property uchar intensity/; s/^property uchar \(red\|green\|blue\)$/property uchar \10/'
  tail -c +$((hdr + 1)) normals.ply; } > intensity.ply
for args in "normals.ply --color height" "intensity.ply"; do
  "$lucent" render $args -o ramp.pfm "${view[@]}" -q 2> /dev/null
  for p in 2 3; do
    on $p render $args -o ramp-$p.pfm "${view[@]}" 2> ramp-$p.log || fail "$args, P = $p: exit $?"
    cmp ramp.pfm ramp-$p.pfm || fail "$args: the PFM of P = $p differs from one process"
    grep -q "each counted and sampled about" ramp-$p.log || fail "$args, P = $p: not streamed: $(cat ramp-$p.log)"
  done
done
status=0; on 2 info bare.ply > /dev/null 2> info.log || status=$?
[ $status -ne 0 ] && grep -q "only render and normals" info.log || fail "info ran on 2 ranks"
ls .*.tmp* > /dev/null 2>&1 && fail "a temporary file was left behind"
echo "mpi end to end: ok"
