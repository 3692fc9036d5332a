#!/usr/bin/env bash
# Installs the pinned laz-perf (package-lock.json: laz-perf 0.0.7) into DIR with `npm ci`,
# beside a copy of decode.js, for the LAZ cross-checks. When node, npm or the registry
# is missing it exits 77 (ctest's skip) with the reason, except under CI=true, where
# the cross-check is required and it exits 1.
set -uo pipefail
dir=${1:?usage: install.sh DIR}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$dir"
cp "$here/package.json" "$here/package-lock.json" "$here/decode.js" "$dir/"

installed_version() {
  (cd "$dir" && node -e 'process.stdout.write(require("laz-perf/package.json").version)' 2>/dev/null)
}
give_up() {
  echo "laz-perf not installed: $1"
  if [ "${CI:-}" = true ]; then echo "CI=true: the laz-perf cross-check is required"; exit 1; fi
  exit 77
}

command -v node > /dev/null || give_up "node not found (Debian package nodejs)"
[ "$(installed_version)" = 0.0.7 ] && exit 0
command -v npm > /dev/null || give_up "npm not found (Debian package npm)"
if ! (cd "$dir" && timeout 300 npm ci --no-audit --no-fund --loglevel=error); then
  give_up "npm ci failed (is the npm registry reachable?)"
fi
[ "$(installed_version)" = 0.0.7 ] || give_up "npm ci did not install laz-perf 0.0.7"
echo "laz-perf $(installed_version) installed in $dir"
