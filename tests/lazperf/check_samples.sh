#!/usr/bin/env bash
# Checks the cross-check decoder itself: laz-perf (installed by install.sh in DIR) must
# decode every sample in SAMPLES to its .decoded.las reference byte for byte, so that a
# difference between Lucent and laz-perf elsewhere points at Lucent.
set -uo pipefail
dir=${1:?usage: check_samples.sh DIR SAMPLES}
samples=${2:?usage: check_samples.sh DIR SAMPLES}
if [ ! -f "$dir/node_modules/laz-perf/package.json" ]; then
  echo "laz-perf is not installed in $dir (see lazperf.Install)"
  [ "${CI:-}" = true ] && exit 1
  exit 77
fi
if [ ! -d "$samples" ]; then echo "$samples absent (shared data not checked out)"; exit 77; fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
checked=0 failed=0
for reference in "$samples"/*.decoded.las; do
  name=$(basename "$reference" .decoded.las)
  if ! node "$dir/decode.js" "$samples/$name.laz" --las "$work/$name.las"; then
    failed=$((failed + 1)); continue
  fi
  if cmp -s "$work/$name.las" "$reference"; then checked=$((checked + 1))
  else echo "$name: laz-perf's decoding differs from $reference"; failed=$((failed + 1)); fi
done
echo "$checked samples decoded to their references, $failed failed"
[ "$checked" -gt 0 ] && [ "$failed" -eq 0 ]
