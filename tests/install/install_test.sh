#!/usr/bin/env bash
# Installs the build into a temporary prefix, then uses it as an outside program would:
# the command, a C++ program built with find_package(Lucent) and one with pkg-config,
# and the Python module imported from the prefix. Usage: install_test.sh BUILD SOURCE PYDIR
set -euo pipefail
build=$1 source=$2 pydir=${3:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" > "$work/install.log"

"$prefix/bin/lucent" --version | tee "$work/version"
grep -q '^lucent [0-9]' "$work/version"
grep -q 'Python: ' "$work/version"
test -f "$prefix/share/bash-completion/completions/lucent"
if command -v help2man > /dev/null; then
  for page in lucent lucent-render lucent-normals lucent-planes; do
    test -s "$prefix/share/man/man1/$page.1" || { echo "missing man page $page.1"; exit 1; }
  done
  grep -qF 'light\-space' "$prefix/share/man/man1/lucent-render.1"  # help2man escapes hyphens
fi

lib=$(find "$prefix" -name 'liblucent.so' | head -1)
test -n "$lib" || { echo "no liblucent.so installed"; exit 1; }
libdir=$(dirname "$lib")

cmake -S "$source/tests/install/consumer" -B "$work/cmake-consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" > "$work/consumer.log"
cmake --build "$work/cmake-consumer" >> "$work/consumer.log"
"$work/cmake-consumer/render_plane" "$work/cmake.pfm"

export PKG_CONFIG_PATH=$libdir/pkgconfig
g++ -O2 "$source/tests/install/consumer/RenderPlane.cpp" -o "$work/render_plane_pc" \
  $(pkg-config --cflags --libs lucent) -Wl,-rpath,"$libdir"
"$work/render_plane_pc" "$work/pkgconfig.pfm"
cmp "$work/cmake.pfm" "$work/pkgconfig.pfm"

if [ -n "$pydir" ]; then
  PYTHONPATH="$prefix/$pydir" /usr/bin/python3 - "$prefix" <<'PY'
import sys
import numpy as np
import lucent
assert lucent.__file__.startswith(sys.argv[1]), lucent.__file__
xyz = np.random.default_rng(3).random((5000, 3))
image = lucent.render(lucent.PointCloud(xyz, normals=np.tile([0, 0, 1.0], (5000, 1))), width=40, height=30, repeat=6)
assert image.shape == (30, 40, 3) and image.max() > 0.05, image.max()
print(f"python: lucent {lucent.__version__} from {lucent.__file__}: image {image.shape}, max {image.max():.3f}")
PY
fi
echo "install test: ok"
