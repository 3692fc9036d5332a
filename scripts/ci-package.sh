#!/usr/bin/env bash
# CI only (CI=true, as root, after scripts/test.sh built build/): makes the .deb from the
# same build tree, installs it with apt as a user would, runs the installed command and
# the Python module with Debian's /usr/bin/python3, then purges the package.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${CI:-}" != "true" ] || [ "$(id -u)" -ne 0 ]; then
  echo "ci-package: CI only (CI=true, as root): it installs and purges a system package" >&2
  exit 0
fi
start=$SECONDS
rm -f build/lucent_*.deb
(cd build && cpack -G DEB > cpack.log 2>&1) || { cat build/cpack.log; exit 1; }
deb=$(ls build/lucent_*.deb)
echo "ci-package: built $deb ($(du -k "$deb" | cut -f1) KiB)"
dpkg-deb -f "$deb" Depends
DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "./$deb" > /dev/null
trap 'DEBIAN_FRONTEND=noninteractive apt-get purge -y -qq lucent > /dev/null' EXIT
test "$(command -v lucent)" = /usr/bin/lucent
/usr/bin/lucent --version
test -f /usr/lib/python3/dist-packages/lucent/__init__.py
(cd / && /usr/bin/python3 - <<'PY'
import numpy as np
import lucent
assert lucent.__file__.startswith("/usr/lib/python3/dist-packages/"), lucent.__file__
rng = np.random.default_rng(5)
xyz = np.column_stack([rng.random(20000) * 4, rng.random(20000) * 3, np.zeros(20000)])
image = lucent.render(lucent.PointCloud(xyz), width=64, height=48, repeat=8)
assert image.shape == (48, 64, 3) and image.max() > 0.05
print(f"ci-package: import lucent {lucent.__version__} from {lucent.__file__} and render: ok")
PY
)
man -w lucent-render > /dev/null 2>&1 || test -f /usr/share/man/man1/lucent-render.1
echo "ci-package: install, run, purge in $((SECONDS - start)) s"
